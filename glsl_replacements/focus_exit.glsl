    // Focus: refine and shade the hit outside the sample loop, then end the ray or resume it.
    // A crossing between the last sample and the end of the ray, unless the ray ended where its
    // context saturated (VTK's early termination: the focus behind it is hidden).
    if (fc_seeking && !fc_hit && g_fragColor.a <= g_opacityThreshold)
    {
      fc_hit = fc_crossingAtEnd();
    }
    if (!fc_hit)
    {
      if (fc_restartFromEntry())
      {
        continue;
      }
      break;
    }
    fc_hit = false;
    fc_seeking = false;
    if (fc_belowValue == fc_isoN)
    {
      // the bracket starts at the box entry or where the ray enters what the clip planes keep
      fc_belowPos = fc_clipStart(fc_belowPos, fc_abovePos);
      fc_belowValue = fc_value(fc_belowPos);
    }
    // Where the volume's box cuts the object (the ray enters at or above the isovalue) the hit
    // is the entry point and its normal that of the box face (or of the clip plane that cuts
    // it): the field's gradient there is tangent to the cut.
    bool fc_cap = fc_belowValue >= fc_isoN;
    vec3 fc_p = fc_cap ? fc_belowPos : fc_refine(fc_belowPos, fc_abovePos);
    vec3 fc_diffuseRGB;
    vec3 fc_capG = fc_clipCapGradient();
    vec3 fc_rgb = fc_shadeHit(fc_p, fc_cap ? (fc_capG != vec3(0.0) ? fc_toEye(fc_capG) : fc_entryGradient(fc_p))
                                           : fc_eyeGradient(fc_p), fc_diffuseRGB);
    fc_styleHit(fc_p, fc_rgb, fc_diffuseRGB);
    // The depth written lies behind the hit by fc_depthBias mm plus, like a slope-scaled polygon
    // offset, the depth the surface spans over fc_depthSlope pixels (large where the surface is
    // seen edge-on), so lines drawn on the surface pass the depth test; 0 and 0 give the exact depth.
    float fc_tan = sqrt(max(1.0 - fc_facing * fc_facing, 0.0)) / max(fc_facing, 0.05);
    float fc_behind = (fc_depthBias + fc_depthSlope * fc_pixelMM * fc_tan) / (in_sampleDistance * fc_rayStep);
    fc_focusDepth = fc_windowDepth(fc_p + g_dirStep * fc_behind);
    if (fc_layerMode != 0)
    {
      // 1: the focus-only, diffusely lit layer, its alpha (1 + 254 x light fraction) / 255;
      // 2: depth only (for the line layer);
      // 3: the context in front of the focus (the ray ends at the hit, the focus not added);
      // 4: the principal curvatures (written into fc_diffuseRGB by fc_styleHit).
      if (fc_layerMode != 3)
      {
        g_fragColor = fc_layerMode == 1 || fc_layerMode == 4
          ? vec4(fc_diffuseRGB, fc_layerMode == 1 ? (1.0 + 254.0 * fc_lit) / 255.0 : 1.0)
          : vec4(0.0);
      }
      break;
    }
    // the focus region's weight at the hit fades the focus across the region's border
    float fc_opacity = fc_focusOpacity * fc_hitWeight(fc_p);
    g_fragColor += (1.0 - g_fragColor.a) * fc_opacity * vec4(fc_rgb, 1.0);
    if (fc_opacity >= 1.0 || g_fragColor.a > g_opacityThreshold)
    {
      break;
    }
  }
