// Ambient occlusion of the context (thesis §5.2, the idea of its Listing B.7), on the fly and
// only for samples that show (opacity > 0): the transfer-function opacity of the neighbours at
// fc_aoRadius voxels, the 6 face neighbours (the fetches of a central-difference gradient) or,
// with fc_aoNeighbours 26, the whole 3x3x3 block. If the most opaque neighbour is more opaque
// than the sample, the sample is occluded by
//   occlusion = sum of max(neighbour - own, 0) / (neighbours x most opaque)   in (0, 1]
// (1 in a cavity closed on every side, 1/6 beside a flat wall with 6 neighbours): its colour is
// darkened by 1 - fc_aoDarkening x occlusion and its opacity moved by fc_aoOpacity x occlusion
// towards the most opaque neighbour's. The comparison is of opacities before any correction for
// a per-ray step (``own`` is the sample's); the move scales the sample's own corrected opacity.
// A neighbour that the cropping box or a clip plane cuts away is empty (fc_clipKeeps).

float fc_contextOpacityAt(vec3 p)
{
  if (!fc_clipKeeps(p))
  {
    return 0.0;
  }
  float v = texture3D(in_volume[0], p).r * in_volume_scale[0].r + in_volume_bias[0].r;
  return min(computeOpacity(vec4(v)) * fc_contextOpacityScale, 1.0);
}

vec4 fc_ambientOcclusion(vec4 c, float own)
{
  vec3 h = fc_aoRadius * in_cellStep[0];
  float most = 0.0;
  float excess = 0.0;
  if (fc_aoNeighbours == 6)
  {
    vec3 n1 = vec3(fc_contextOpacityAt(g_dataPos + vec3(h.x, 0.0, 0.0)),
                   fc_contextOpacityAt(g_dataPos + vec3(0.0, h.y, 0.0)),
                   fc_contextOpacityAt(g_dataPos + vec3(0.0, 0.0, h.z)));
    vec3 n2 = vec3(fc_contextOpacityAt(g_dataPos - vec3(h.x, 0.0, 0.0)),
                   fc_contextOpacityAt(g_dataPos - vec3(0.0, h.y, 0.0)),
                   fc_contextOpacityAt(g_dataPos - vec3(0.0, 0.0, h.z)));
    vec3 m = max(n1, n2);
    most = max(m.x, max(m.y, m.z));
    vec3 e = max(n1 - own, 0.0) + max(n2 - own, 0.0);
    excess = e.x + e.y + e.z;
  }
  else
  {
    for (int i = 0; i < 27; ++i)
    {
      vec3 o = vec3(float(i % 3 - 1), float((i / 3) % 3 - 1), float(i / 9 - 1));
      if (i != 13)
      {
        float n = fc_contextOpacityAt(g_dataPos + o * h);
        most = max(most, n);
        excess += max(n - own, 0.0);
      }
    }
  }
  if (!(most > own))
  {
    return c;
  }
  float occlusion = excess / (float(fc_aoNeighbours) * most);
  float alpha = min(c.a * mix(1.0, most / own, fc_aoOpacity * occlusion), 1.0);
  return vec4(c.rgb * (1.0 - fc_aoDarkening * occlusion), alpha);
}
