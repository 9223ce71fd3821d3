// Shade the refined focus hit at p (texture coordinates), once per ray.
// Gradients are taken in texture space and carried to eye space with the inverse transpose
// of the texture-to-eye matrix, which holds the voxel spacing and the direction matrix.
vec3 fc_toEye(vec3 gTex)
{
  return transpose(inverse(mat3(fc_texToView))) * gTex;
}

vec3 fc_eyeGradient(vec3 p)
{
  return fc_toEye(fc_gradient(p));
}

// A gradient (pointing into the object) at a box-entry hit p: across the face of the volume's
// box the ray entered through (the face p lies on, within 1 % of a voxel, that the ray enters).
// Zero where p lies on no such face (the near plane cut the box: the cap faces the viewer).
vec3 fc_entryGradient(vec3 p)
{
  vec3 toMin = (p - in_texMin[0]) / in_cellStep[0];
  vec3 toMax = (in_texMax[0] - p) / in_cellStep[0];
  vec3 gap = mix(toMax, toMin, step(0.0, g_dirStep));  // distance to the face entered per axis
  gap = mix(vec3(1e30), abs(gap), notEqual(g_dirStep, vec3(0.0)));
  int axis = gap.x <= gap.y && gap.x <= gap.z ? 0 : (gap.y <= gap.z ? 1 : 2);
  if (gap[axis] > 0.01)
  {
    return vec3(0.0);
  }
  vec3 g = vec3(0.0);
  g[axis] = sign(g_dirStep[axis]);
  return fc_toEye(g);
}

// gEye: a gradient in eye space (towards higher values); zero: the normal faces the viewer.
vec3 fc_shadeHit(vec3 p, vec3 gEye, out vec3 diffuse)
{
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
