  // Adaptive sampling diagnostics: fc_adaptiveView 1 writes how the ray was sampled
  // (red: the high rate from the start, green: corrected, blue: the low rate throughout).
  if (fc_adaptiveView == 1)
  {
    g_fragColor = fc_corrected ? vec4(0.0, 1.0, 0.0, 1.0) :
      (fc_lowRate ? vec4(0.0, 0.0, 1.0, 1.0) : vec4(1.0, 0.0, 0.0, 1.0));
  }
