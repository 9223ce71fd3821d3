    // Focus: the context saturated before the focus was found. VTK would end the ray here and
    // leave the focus depth unset, so lines behind the focus would show. The ray keeps seeking
    // (fetch and test only, no compositing) with its colour set aside, so the depth the lines
    // are tested against is the focus depth whatever the context in front of it: blending order
    // focus -> context -> lines, the lines never covered by the context, only by the focus.
    // In the shader only while lines are drawn (ShaderFeatures.seek_through_context): nothing
    // else needs the focus behind a saturated context, and the seek costs frame time.
    if (fc_seeking && g_fragColor.a > g_opacityThreshold)
    {
      fc_held = g_fragColor;
      fc_holding = true;
      g_fragColor = vec4(0.0);
    }
