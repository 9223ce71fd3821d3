g_srcColor.a = fc_seeThrough(g_srcColor.a, g_dataPos);  // Focus region: see-through context
