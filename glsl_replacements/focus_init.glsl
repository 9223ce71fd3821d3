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
    // The style pass's focus-diffuse pass draws over the depth buffer of the frame's final
    // pass, which holds the focus depth wherever the focus lies (the seek through a saturated
    // context is on for edge styles), pushed behind the hit for the line overlay, and keeps
    // it (focus_depth_exit.glsl). VTK ends the ray at that depth: two steps past it, the
    // sample after the crossing is inside the ray (with no push the depth is the surface).
    // The ray marches from the box entry as in the final pass; it skips the context.
    g_terminatePos += 2.0 * g_dirStep;
    g_terminatePointMax += 2.0;
  }
  for (int fc_segment = 0; fc_segment < 2; ++fc_segment)
  {
