// No object-space style on the focus hit.
void fc_styleHit(vec3 p, inout vec3 rgb, inout vec3 diffuse)
{
}
