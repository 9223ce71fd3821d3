  // Focus: the hit's depth goes to the depth buffer (so overlays can be depth-tested against the
  // focus surface); elsewhere keep the depth that was there before the volume was drawn.
  float fc_before = texture2D(in_depthSampler, (gl_FragCoord.xy - in_windowLowerLeftCorner) * in_inverseWindowSize).x;
  if (fc_keptDepth != 0)
  {
    // A pass over the final pass's depth keeps it: where it met the focus it computed that
    // depth (the same hit; the buffer holds it rounded), which GL's depth test (less) would
    // drop, so it writes the nearer of it and the depth there 2^-16 nearer (far below the line
    // overlay's tolerance); a ray that met no focus draws nothing. (Writing the depth that is
    // there drops about two thirds of the layer: mutant kept-depth-rewritten.)
    if (fc_focusDepth < 0.0)
    {
      discard;
    }
    gl_FragDepth = min(fc_focusDepth, fc_before) - 1.0 / 65536.0;
  }
  else
  {
    gl_FragDepth = fc_focusDepth >= 0.0 ? fc_focusDepth : fc_before;
  }
