    // Adaptive sampling: a low-rate ray that found the focus looks for the first crossing again
    // at the high rate inside the coarse bracket, so a thin feature the coarse step jumped over
    // is found and the refinement starts from a fine bracket.
    if (fc_hit && fc_lowRate && fc_correction != 0)
    {
      fc_correct(fc_belowPos);
      for (int fc_i = 0; fc_i < 64; ++fc_i)
      {
        vec3 fc_q = g_dataPos + g_dirStep;
        if (dot(fc_abovePos - fc_q, g_dirStep) <= 0.0)
        {
          break;  // the coarse sample at or above the isovalue ends the bracket
        }
        float fc_v = fc_value(fc_q);
        g_dataPos = fc_q;
        if (fc_v >= fc_isoN)
        {
          fc_abovePos = fc_q;
          fc_aboveValue = fc_v;
          break;
        }
        fc_belowPos = fc_q;
        fc_belowValue = fc_v;
      }
      g_dataPos = fc_abovePos;
    }
