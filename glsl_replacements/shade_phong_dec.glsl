// Phong shading of the focus surface (white specular); `diffuse` gets the ambient + diffuse part.
// The direct light (diffuse and specular) is scaled by fc_lightFraction (shadows).
vec3 fc_shade(vec3 N, vec3 V, vec3 L, out vec3 diffuse)
{
  float nl = max(dot(N, L), 0.0) * fc_lightFraction;
  diffuse = fc_focusColor * (fc_ambient + fc_diffuse * nl);
  vec3 R = reflect(-L, N);
  float spec = nl > 0.0 ? fc_specular * pow(max(dot(R, V), 0.0), fc_shininess) : 0.0;
  return diffuse + vec3(spec);
}
