g_srcColor.a = fc_contextOpacityScale > 0.0 ? 1.0 - pow(max(1.0 - computeOpacity(scalar), 0.0), fc_contextOpacityScale) : 0.0;  // Context: opacity scale s, step-invariant: 1 - (1 - a)^s
