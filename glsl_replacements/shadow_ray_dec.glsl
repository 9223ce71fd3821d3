// Ray-cast shadow of the focus hit (thesis §5.3): one shadow ray from p (texture coordinates)
// towards the light, in direction L (eye coordinates, unit) over lightMM mm. Returns the share
// of the light that reaches p: 1 - min(entries, N) / N, where entries counts the times the ray
// enters the focus surface (goes from below to at-or-above the isovalue) inside the focus region
// (fc_focusHere: outside it the isosurface is context, which casts no shadow) and N is
// fc_shadowRange (1: hard shadows; more: thin or few occluders shade less, §5.3.3).
// - Early termination: the ray stops at the nearer of the light and the exit of the volume's
//   box (fc_shadowBoxExit 0: at the light only; a directional light always stops at the box).
// - Adaptive sampling (§5.3.1): while a sample is within fc_shadowQuality (a fraction of the
//   data range) of the isovalue the step is 1/8 of fc_shadowStep (mm).
// - Jitter (§5.3.2): the first sample lies fc_shadowStart mm plus a random fraction of the first
//   step from p, a hash of the pixel (and of fc_shadowSeed, which changes per frame only if
//   asked).

// A uniform random number in [0, 1) from the pixel and the seed (Wang's integer hash).
float fc_pixelRandom()
{
  uint h = uint(gl_FragCoord.x) * 1973u + uint(gl_FragCoord.y) * 9277u + uint(fc_shadowSeed) * 26699u;
  h = (h ^ 61u) ^ (h >> 16u);
  h *= 9u;
  h ^= h >> 4u;
  h *= 0x27d4eb2du;
  h ^= h >> 15u;
  return float(h) * (1.0 / 4294967296.0);
}

float fc_shadow(vec3 p, vec3 L, float lightMM)
{
  vec3 d = inverse(mat3(fc_texToView)) * L;  // texture units per mm along the shadow ray
  float endMM = lightMM;
  if (fc_shadowBoxExit != 0 || fc_lightPoint == 0)
  {
    vec3 face = mix(in_texMin[0], in_texMax[0], step(0.0, d));  // the faces the ray leaves by
    for (int a = 0; a < 3; ++a)
    {
      if (abs(d[a]) > 1e-30)
      {
        endMM = min(endMM, max((face[a] - p[a]) / d[a], 0.0));
      }
    }
  }
  endMM = min(endMM, fc_clipExit(p, d));  // cut-away geometry casts no shadow
  float coarse = fc_shadowStep;
  float fine = 0.125 * coarse;
  // the hit lies on the isovalue, so with adaptive sampling the first step is a fine one
  float first = fc_shadowQuality > 0.0 ? fine : coarse;
  float t = fc_shadowStart + (fc_shadowJitter != 0 ? fc_pixelRandom() * first : 0.0);
  int entries = 0;
  bool inside = false;
  for (int i = 0; i < 1000000 && t < endMM; ++i)
  {
    float v = fc_value(p + d * t);
    bool now = v >= fc_isoN;
    if (now && !inside && fc_focusHere(p + d * t, true))
    {
      entries += 1;
      if (entries >= fc_shadowRange)
      {
        break;
      }
    }
    inside = now;
    t += abs(v - fc_isoN) <= fc_shadowQuality ? fine : coarse;
  }
  return 1.0 - float(min(entries, fc_shadowRange)) / float(fc_shadowRange);
}
