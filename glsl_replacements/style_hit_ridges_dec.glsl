// Ridge and valley lines on the focus: where the larger principal curvature exceeds
// fc_ridgeThreshold (a crest) the surface takes fc_ridgeColor, where the smaller is below
// -fc_valleyThreshold (a crease) fc_valleyColor. Only the final colour: the diffuse layer that
// image-space edges read stays plain.
void fc_styleHit(vec3 p, inout vec3 rgb, inout vec3 diffuse)
{
  vec2 k = fc_curvatures(p);
  fc_curvatureLayer(k, diffuse);
  if (k.x > fc_ridgeThreshold)
  {
    rgb = fc_ridgeColor;
  }
  else if (k.y < -fc_valleyThreshold)
  {
    rgb = fc_valleyColor;
  }
}
