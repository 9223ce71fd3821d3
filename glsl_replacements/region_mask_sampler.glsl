uniform sampler3D fc_mask;
