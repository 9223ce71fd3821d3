g_srcColor = fc_ambientOcclusion(g_srcColor, min(computeOpacity(scalar) * fc_contextOpacityScale, 1.0));  // Context: ambient occlusion
        g_srcColor.rgb *= g_srcColor.a;
