// Context: desaturation of each context sample's colour towards its Rec. 709 grey (only in the
// shader while the scene's desaturation is not 0).
vec4 fc_contextColor(vec4 c)
{
  float grey = dot(c.rgb, vec3(0.2126, 0.7152, 0.0722));
  return vec4(mix(c.rgb, vec3(grey), fc_desaturation), c.a);
}
