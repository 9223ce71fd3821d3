g_srcColor.a = 1.0 - pow(max(1.0 - min(computeOpacity(scalar) * fc_contextOpacityScale, 1.0), 0.0), fc_rayStep);  // Context: opacity scale, corrected for the ray's step
