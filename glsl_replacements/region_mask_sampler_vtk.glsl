uniform int fc_mask;
