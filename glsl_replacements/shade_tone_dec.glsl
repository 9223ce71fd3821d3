// Tone (Gooch) shading, thesis Eq 3.4 as its text describes it: t = (1 + N.L) / 2 weights the
// warm colour, so surfaces facing the light are warm and those facing away are cool. A shadow
// scales the lit half (N.L > 0) by fc_lightFraction: a shadowed surface takes the tone of one
// seen edge-on by the light, continuous across the terminator.
vec3 fc_shade(vec3 N, vec3 V, vec3 L, out vec3 diffuse)
{
  float nl = dot(N, L);
  float t = 0.5 * (1.0 + (nl > 0.0 ? nl * fc_lightFraction : nl));
  diffuse = t * fc_warm + (1.0 - t) * fc_cool;
  return diffuse;
}
