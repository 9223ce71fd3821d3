// Cel shading, thesis Eq 3.9: the diffuse intensity I = max(N.L, 0) quantised to n levels,
// floor(I * n) / n, plus an outline where the surface turns away from the viewer (|N.V| small).
// A shadow scales I by fc_lightFraction before the quantisation.
vec3 fc_shade(vec3 N, vec3 V, vec3 L, out vec3 diffuse)
{
  float n = float(max(fc_bands, 1));
  float level = floor(max(dot(N, L), 0.0) * fc_lightFraction * n) / n;
  diffuse = fc_focusColor * (fc_ambient + fc_diffuse * level);
  if (abs(dot(N, V)) < fc_outline)
  {
    diffuse = fc_outlineColor;
  }
  return diffuse;
}
