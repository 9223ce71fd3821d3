// The curvature layer without ridge and valley lines (OffscreenRenderer.principal_curvatures).
void fc_styleHit(vec3 p, inout vec3 rgb, inout vec3 diffuse)
{
  fc_curvatureLayer(fc_curvatures(p), diffuse);
}
