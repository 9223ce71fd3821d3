  // Focus region: a ray that never meets the region has no focus; it is plain context from the
  // start (no focus test per sample, and VTK's early termination applies to it).
  fc_seeking = fc_rayMeetsRegion();
