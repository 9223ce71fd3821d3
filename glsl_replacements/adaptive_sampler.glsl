uniform sampler2D fc_importance;
