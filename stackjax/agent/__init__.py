"""The goal-conditioned SAC agent, split the way Brax splits it: `networks` (ReNN and
MLP modules), `normalizer` (shared running statistics), `losses` (SAC objectives) and
`sac` (state, acting and one update step)."""
