uniform int fc_importance;
