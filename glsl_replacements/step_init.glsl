  // Time-critical sampling: the controller's step for this frame (a uniform, 1 at full quality).
  fc_setRayStep(fc_stepScale);
