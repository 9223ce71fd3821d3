// Focus region: a label mask on the volume's grid, as its signed distance field (mm, < 0 inside)
// in an R16 texture laid out like the volume's (sampled at the same texture coordinates, linearly
// interpolated), [0, 1] standing for -fc_maskRange..fc_maskRange. fc_mask is declared as an int
// custom uniform (its texture unit) and turned into a sampler by a post replacement.
float fc_regionDistance(vec3 p)
{
  return (texture(fc_mask, p).r * 2.0 - 1.0) * fc_maskRange;
}

// The ray's segment from its first sample to its end meets the box of the mask's inside voxels
// (fc_maskMin..fc_maskMax, texture coordinates; slab test).
bool fc_rayMeetsRegion()
{
  vec3 a = g_dataPos;
  vec3 ab = g_terminatePos.xyz - a;
  vec3 inv = 1.0 / mix(vec3(1e-30), ab, greaterThan(abs(ab), vec3(1e-30)));
  vec3 t0 = (fc_maskMin - a) * inv;
  vec3 t1 = (fc_maskMax - a) * inv;
  vec3 lo = min(t0, t1);
  vec3 hi = max(t0, t1);
  return max(max(lo.x, lo.y), max(lo.z, 0.0)) <= min(min(hi.x, hi.y), min(hi.z, 1.0));
}
