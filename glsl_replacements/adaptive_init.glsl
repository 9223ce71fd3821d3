  // Adaptive sampling: the previous frame's importance of this pixel picks the ray's rate.
  fc_lowRate = texture(fc_importance,
    (gl_FragCoord.xy - in_windowLowerLeftCorner) * in_inverseWindowSize).r < 0.5;
  if (fc_lowRate)
  {
    fc_setRayStep(fc_stepScale * fc_lowRatio);
  }
  fc_prevPos = g_dataPos;
  fc_backPos = g_dataPos;
