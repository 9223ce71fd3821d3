// Volumetric contours, a context style (Csebfalvi et al. 2001, thesis Eq 3.10-3.12): a sample's
// opacity is its surface weight -- the gradient magnitude (data units per mm) ramped linearly
// from 0 at fc_contourA to 1 at fc_contourB -- times its silhouette weight (1 - |N.V|)^c.
mat3 fc_contourNormalMatrix;  // texture gradients -> eye, set per ray
vec3 fc_contourView;          // the ray direction in eye coordinates, set per ray

float fc_contourOpacity(vec3 p)
{
  vec3 g = fc_contourNormalMatrix * fc_gradient(p);
  float len = length(g);
  if (!(len > 1e-30) || isinf(len))
  {
    return 0.0;
  }
  // fc_value is in VTK's normalised scalar units: back to data units per mm
  float magnitude = len * (in_scalarsRange[0].y - in_scalarsRange[0].x);
  float surface = clamp((magnitude - fc_contourA) / max(fc_contourB - fc_contourA, 1e-30), 0.0, 1.0);
  float silhouette = pow(1.0 - abs(dot(g / len, fc_contourView)), fc_contourC);
  return surface * silhouette;
}
