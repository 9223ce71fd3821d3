  // Clipping, once per ray: the world planes in texture coordinates ((n, d).(M t, 1) is
  // (M^T (n, d)).(t, 1)), and the interval of the ray they keep, in steps from its first sample.
  // The ray starts at the first sample in it (on the same lattice: the jitter is kept) and ends
  // where it leaves; a ray that keeps nothing casts no sample.
  float fc_enter = 0.0;
  float fc_leave = dot(g_terminatePos.xyz - g_dataPos, g_dirStep) / dot(g_dirStep, g_dirStep);
  for (int i = 0; i < fc_clipCount; ++i)
  {
    fc_clipTex[i] = vec4(fc_clipPlanes[4 * i], fc_clipPlanes[4 * i + 1], fc_clipPlanes[4 * i + 2],
                         fc_clipPlanes[4 * i + 3]) * fc_texToWorld;
    float f0 = dot(fc_clipTex[i].xyz, g_dataPos) + fc_clipTex[i].w;
    float df = dot(fc_clipTex[i].xyz, g_dirStep);
    if (df > 0.0)
    {
      fc_enter = max(fc_enter, -f0 / df);
    }
    else if (df < 0.0)
    {
      fc_leave = min(fc_leave, -f0 / df);
    }
    else if (f0 < 0.0)
    {
      fc_leave = -1.0;  // along the plane, on its cut-away side
    }
  }
  float fc_first = ceil(fc_enter);
  if (fc_first > fc_leave)
  {
    g_exit = true;
    g_terminatePos.xyz = ip_textureCoords.xyz;  // no crossing at the end either
    fc_clipBegin = g_terminatePos.xyz + g_dirStep;  // (a restarted ray keeps nothing either)
  }
  else
  {
    g_terminatePos.xyz = g_dataPos + fc_leave * g_dirStep;
    fc_clipBegin = g_dataPos + fc_enter * g_dirStep;
    g_dataPos += fc_first * g_dirStep;
    g_terminatePointMax = g_currentT + length(g_terminatePos.xyz - g_dataPos) / g_lengthStep;
  }
  fc_clipEnd = g_terminatePos.xyz;
