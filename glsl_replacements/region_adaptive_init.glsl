  // Focus region: a ray that meets the region is important for adaptive sampling (the high rate).
  if (fc_lowRate && fc_regionImportance != 0 && fc_rayMeetsRegion())
  {
    fc_lowRate = false;
    fc_setRayStep(fc_stepScale);
  }
