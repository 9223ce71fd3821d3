// See-through region (ClearView): inside the focus region each context sample's opacity a
// becomes 1 - (1 - a)^e, e = mix(1, fc_regionContext, weight): step-invariant like the context
// opacity scale; 0 hides the context there.
float fc_seeThrough(float a, vec3 p)
{
  float e = mix(1.0, fc_regionContext, fc_regionWeight(p));
  return e == 1.0 ? a : (e > 0.0 ? 1.0 - pow(max(1.0 - a, 0.0), e) : 0.0);
}
