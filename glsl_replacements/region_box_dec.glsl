// Focus region: a box along the world axes (centre fc_regionCenter, half sides fc_regionHalf, mm).
float fc_regionDistance(vec3 p)
{
  vec3 q = abs((fc_texToWorld * vec4(p, 1.0)).xyz - fc_regionCenter) - fc_regionHalf;
  return length(max(q, 0.0)) + min(max(q.x, max(q.y, q.z)), 0.0);
}

// The ray's segment from its first sample to its end passes through the box (slab test).
bool fc_rayMeetsRegion()
{
  vec3 a = (fc_texToWorld * vec4(g_dataPos, 1.0)).xyz - fc_regionCenter;
  vec3 ab = (fc_texToWorld * vec4(g_terminatePos.xyz, 1.0)).xyz - fc_regionCenter - a;
  vec3 inv = 1.0 / mix(vec3(1e-30), ab, greaterThan(abs(ab), vec3(1e-30)));
  vec3 t0 = (-fc_regionHalf - a) * inv;
  vec3 t1 = (fc_regionHalf - a) * inv;
  vec3 lo = min(t0, t1);
  vec3 hi = max(t0, t1);
  return max(max(lo.x, lo.y), max(lo.z, 0.0)) <= min(min(hi.x, hi.y), min(hi.z, 1.0));
}
