  // Adaptive sampling diagnostics: fc_adaptiveView 1 writes how the ray was sampled (red: the
  // high rate from the start, green: corrected, blue: the low rate throughout) and keeps the
  // ray's alpha, so the importance map of the next frame is the same as without the view.
  if (fc_adaptiveView == 1)
  {
    vec3 fc_class = fc_corrected ? vec3(0.0, 1.0, 0.0) :
      (fc_lowRate ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0));
    g_fragColor = vec4(fc_class, g_fragColor.a);
  }
