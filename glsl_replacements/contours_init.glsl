  // Volumetric contours: once per ray, the gradient and view directions in eye coordinates.
  mat3 fc_contourTexToView = mat3(g_texToView * inverse(in_cellToPoint[0]));
  fc_contourNormalMatrix = transpose(inverse(fc_contourTexToView));
  fc_contourView = normalize(fc_contourTexToView * g_dirStep);
