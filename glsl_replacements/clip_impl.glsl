    // Clipping: a sample outside the kept interval is skipped (the one VTK's step count lets
    // past its end; those of a ray the focus restarts from the box entry).
    g_skip = g_skip || dot(g_dataPos - fc_clipEnd, g_dirStep) > 0.0
                    || dot(g_dataPos - fc_clipBegin, g_dirStep) < 0.0;
