// The scene's one light (its `lighting` section), shared by the focus shading and its shadows.
// fc_lightPoint 0: a directional light towards fc_lightDir (eye coordinates); 1: a point light
// fc_lightDistance mm from the centre of the volume's box in that direction.

float fc_lit = 1.0;            // the share of the light that reaches the hit (its shadow ray)
float fc_lightFraction = 1.0;  // the share the shading models use (1 in the unshadowed layer)

// The unit direction from pEye (eye coordinates) towards the light, and its distance in mm
// (3e38 for a directional light). A point light at pEye itself shines along fc_lightDir.
vec3 fc_toLight(vec3 pEye, out float distanceMM)
{
  vec3 dir = normalize(fc_lightDir);
  distanceMM = 3.0e38;
  if (fc_lightPoint == 0)
  {
    return dir;
  }
  vec3 centre = (fc_texToView * vec4(0.5 * (in_texMin[0] + in_texMax[0]), 1.0)).xyz;
  vec3 d = centre + fc_lightDistance * dir - pEye;
  distanceMM = length(d);
  return distanceMM > 1e-6 ? d / distanceMM : dir;
}
