    // nor does a ray whose context saturated while seeking the focus (focus_saturation.glsl)
    g_skip = g_skip || fc_holding;
