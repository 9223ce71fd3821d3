// Focus region: a sphere in world coordinates (centre fc_regionCenter, radius fc_regionRadius, mm).
float fc_regionDistance(vec3 p)
{
  return length((fc_texToWorld * vec4(p, 1.0)).xyz - fc_regionCenter) - fc_regionRadius;
}

// The ray's segment from its first sample to its end passes through the sphere.
bool fc_rayMeetsRegion()
{
  vec3 a = (fc_texToWorld * vec4(g_dataPos, 1.0)).xyz;
  vec3 ab = (fc_texToWorld * vec4(g_terminatePos.xyz, 1.0)).xyz - a;
  float t = clamp(dot(fc_regionCenter - a, ab) / max(dot(ab, ab), 1e-30), 0.0, 1.0);
  return length(a + t * ab - fc_regionCenter) <= fc_regionRadius;
}
