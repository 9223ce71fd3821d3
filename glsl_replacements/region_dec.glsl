// Focus region (scene section "region"): the focus isosurface counts only where the region's
// weight is > 0 (1 inside, fading to 0 across fc_regionFalloff inside its border); elsewhere its
// crossings are context like any other sample. fc_regionDistance(p) (region_<kind>_dec.glsl,
// included before this) is a signed distance to the region's border, < 0 inside.
float fc_regionWeight(vec3 p)
{
  float d = fc_regionDistance(p);
  return fc_regionFalloff > 0.0 ? 1.0 - smoothstep(-fc_regionFalloff, 0.0, d) : (d <= 0.0 ? 1.0 : 0.0);
}

// A focus hit at the sample p, at or above the isovalue: p lies in the region and the crossing
// is a real one (`crossing`: the value before was below the isovalue, or unknown at the box
// entry or behind a cut); entering the region inside the object is no surface.
bool fc_focusHere(vec3 p, bool crossing)
{
  return crossing && fc_regionWeight(p) > 0.0;
}

// The focus opacity's factor at the refined hit p: the weight across a smooth border; 1 at a
// sharp one (the hit was accepted at the sample behind it, inside the region).
float fc_hitWeight(vec3 p)
{
  return fc_regionFalloff > 0.0 ? fc_regionWeight(p) : 1.0;
}
