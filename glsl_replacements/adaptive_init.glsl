  // Adaptive sampling: the previous frame's importance of this pixel picks the ray's rate. In
  // the recast pass of the check-after-the-loop variant (fc_recast) the map marks the rays to
  // cast again at the high rate and every other ray ends here.
  float fc_mapValue = texture(fc_importance,
    (gl_FragCoord.xy - in_windowLowerLeftCorner) * in_inverseWindowSize).r;
  if (fc_recast != 0 && fc_mapValue < 0.5)
  {
    discard;
  }
  fc_lowRate = fc_mapValue < 0.5;
  if (fc_lowRate)
  {
    fc_setRayStep(fc_stepScale * fc_lowRatio);
  }
  fc_prevPos = g_dataPos;
  fc_backPos = g_dataPos;
