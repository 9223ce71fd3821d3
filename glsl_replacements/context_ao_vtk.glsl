g_srcColor.rgb *= g_srcColor.a;
