// Shade the refined focus hit at p (texture coordinates), once per ray.
// The gradient is taken in texture space and carried to eye space with the inverse transpose
// of the texture-to-eye matrix, which holds the voxel spacing and the direction matrix.
vec3 fc_shadeHit(vec3 p, out vec3 diffuse)
{
  vec3 gEye = transpose(inverse(mat3(fc_texToView))) * fc_gradient(p);
  vec4 pEye = fc_texToView * vec4(p, 1.0);
  bool perspective = in_projectionMatrix[2][3] != 0.0;
  vec3 V = perspective ? normalize(-pEye.xyz / pEye.w) : vec3(0.0, 0.0, 1.0);
  float len = length(gEye);
  // The outward normal points to lower values; on a flat plateau (zero gradient) face the viewer.
  vec3 N = (len > 1e-30 && !isnan(len) && !isinf(len)) ? -gEye / len : V;
  if (dot(N, V) < 0.0)
  {
    N = -N;
  }
  fc_facing = dot(N, V);
  fc_pixelMM = 2.0 * (perspective ? -pEye.z / pEye.w : 1.0) * in_inverseWindowSize.y / in_projectionMatrix[1][1];
  // The shadow ray: none in the depth-only pass, none where the surface faces away from the
  // light (in its own shadow: no light reaches it). The focus-only layer is shaded unshadowed.
  float lightMM;
  vec3 L = fc_toLight(pEye.xyz / pEye.w, lightMM);
  fc_lit = fc_layerMode == 2 ? 1.0 : (dot(N, L) <= 0.0 ? 0.0 : fc_shadow(p, L, lightMM));
  fc_lightFraction = fc_layerMode == 0 ? fc_lit : 1.0;
  return clamp(fc_shade(N, V, L, diffuse), 0.0, 1.0);
}
