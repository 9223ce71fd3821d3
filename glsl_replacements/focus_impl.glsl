    // Focus: stop the sample loop at the first sample at or above the isovalue. The sample is
    // fetched once: VTK's compositing below reads fc_raw (see shared_fetch.glsl). A sample VTK
    // skips (g_skip: cropped away) is not part of the surface: it is not tested, and a crossing
    // right after it starts there with its value unknown, like one at the box entry (a cap).
    // Outside the focus region (fc_focusHere) a crossing is context.
    fc_raw = texture3D(in_volume[0], g_dataPos);
    if (fc_seeking)
    {
      float fc_v = g_skip ? fc_isoN : fc_raw.r * in_volume_scale[0].r + in_volume_bias[0].r;
      if (!g_skip && fc_v >= fc_isoN && fc_focusHere(g_dataPos, fc_belowValue <= fc_isoN))
      {
        fc_hit = true;
        fc_abovePos = g_dataPos;
        fc_aboveValue = fc_v;
        break;
      }
      fc_belowPos = g_dataPos;
      fc_belowValue = fc_v;
    }
    // the focus-only layer passes draw no context (the context-front pass, 3, does)
    g_skip = g_skip || (fc_layerMode != 0 && fc_layerMode != 3);
