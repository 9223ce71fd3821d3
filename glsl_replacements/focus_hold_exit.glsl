    // Focus: a ray that sought the focus through its saturated context reached the end of the
    // ray or the focus; its colour is the context that saturated.
    if (fc_holding)
    {
      if (!fc_hit)
      {
        fc_hit = fc_crossingAtEnd();  // between the last sample and the end of the ray
      }
      g_fragColor = fc_held;
      fc_holding = false;
    }
