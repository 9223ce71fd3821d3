// Focus region: a lens, the circle on the screen around fc_lensCenter (fractions of the viewport,
// x right, y down) of radius fc_lensRadius (a fraction of the viewport height). Distances are in
// lens radii, so fc_regionFalloff is a fraction of the radius.
float fc_regionDistance(vec3 p)
{
  vec2 size = 1.0 / in_inverseWindowSize;
  vec2 pixel = gl_FragCoord.xy - in_windowLowerLeftCorner;
  vec2 center = vec2(fc_lensCenter.x, 1.0 - fc_lensCenter.y) * size;
  return length(pixel - center) / (fc_lensRadius * size.y) - 1.0;
}

bool fc_rayMeetsRegion()
{
  return fc_regionDistance(g_dataPos) <= 0.0;
}
