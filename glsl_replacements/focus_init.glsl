  // Focus: once per ray. The isovalue (data units) in VTK's normalised scalar units; the outer
  // loop lets the ray resume behind a semi-transparent focus hit.
  fc_isoN = (fc_iso - in_scalarsRange[0].x) / max(in_scalarsRange[0].y - in_scalarsRange[0].x, 1e-30);
  // the bracket of a crossing before the first sample starts at the box entry (VTK's first
  // sample lies one step or a jittered fraction inside it)
  fc_belowPos = ip_textureCoords.xyz;
  fc_belowValue = fc_isoN;  // not fetched there
  // g_texToView lacks the point-data half-texel adjustment that the texture coordinates carry
  fc_texToView = g_texToView * inverse(in_cellToPoint[0]);
  if (fc_keptDepth != 0)
  {
    // over the final pass's depth (focus_dec.glsl): two steps past it, so that the sample after
    // a crossing just behind the depth is inside the ray; the rays with no focus end at once,
    // the others start a few steps before it
    float fc_k = fc_stepsBeforeKeptDepth();
    g_terminatePos += 2.0 * g_dirStep;
    g_terminatePointMax += 2.0;
    if (fc_keptDepthMissesFocus(fc_k))
    {
      g_exit = true;  // FC_NO_FOCUS_EXIT (a test marks these rays)
      fc_seeking = false;
    }
    else
    {
      fc_startNearDepth(fc_k);
    }
  }
  for (int fc_segment = 0; fc_segment < 2; ++fc_segment)
  {
