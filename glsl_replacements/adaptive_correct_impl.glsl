    // Adaptive sampling, correction in the loop: a low-rate ray whose alpha reached the
    // threshold with the previous sample goes back one sample further, to the start of the
    // coarse interval before it (sampled only at its start, it underestimates a rising
    // opacity), and continues from there at the high rate. High-rate rays skip all of it.
    if (fc_lowRate && fc_correction != 0)
    {
      if (g_fragColor.a >= fc_alphaThreshold)
      {
        g_fragColor = fc_backColor;
        fc_correct(fc_backPos);
      }
      fc_backColor = fc_prevColor;
      fc_backPos = fc_prevPos;
      fc_prevColor = g_fragColor;
      fc_prevPos = g_dataPos;
    }
