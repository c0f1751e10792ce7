"""The shipped UAV learned-arbiter policy, trained at n_f = 5 (``uav-learned``;
docs/learned_arbiter.md says how it was made)."""
