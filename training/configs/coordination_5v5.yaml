# The learned coordination layer of issue 18: 8 plain CAMBADA roles (no "auto"), 5v5, trained
# under the sensing and radio of the coordination grid (docs/experiments.md), in a league.
# - Start: CAMBADA's role choices cloned into the policy (training.imitation, 300k decisions),
#   then MaskablePPO with a small step and clip, anchored on the cloned roles after every update
#   (without the anchor the first try fell from -0.13 to -0.50 goals per match vs CAMBADA in
#   500k steps: the early updates' noise undid the start).
# - Sensing of the learner (blue), fixed per field: the 25 cells of the grid, radio quality
#   {0, .25, .5, .75, 1} x field of view {60, 120, 180, 270, 360} deg with position noise
#   0.05 + 0.02 d m, plus 7 fields of full information (360 deg, no noise, every packet).
# - Opponent: a league, 8 fields each: CAMBADA, CAMBADA, chase, and the policy's own past
#   checkpoints (the pool); the opponent perceives everything (360 deg, no noise, lossless
#   radio: its sections are on only so a pool checkpoint plays with the learner's layout).
action_level: role
algo: maskable_ppo
team_size: 5
opponent: league:cambada+cambada+chase
eval_opponent: cambada
seed: 0
total_steps: 4_000_000
num_fields: 32               # 160 SB3 slots
role_period: 5               # a role is held 5 x 40 ms = 0.2 s
imitation_samples: 300_000
imitation_epochs: 4
imitation_anchor: 8          # 8 x 2,048 samples of CAMBADA's roles after every PPO update
env:
  duration: 120.0
  sensing:
    blue:
      fov: {per_field: [180, 120, 360, 120, 60, 360, 360, 120, 270, 120, 270, 360, 270, 360, 270, 60, 360, 180, 60, 270, 180, 60, 180, 360, 360, 180, 360, 360, 360, 120, 60, 360]}
      noise_base: {per_field: [0.05, 0.05, 0, 0.05, 0.05, 0.05, 0, 0.05, 0.05, 0.05, 0.05, 0, 0.05, 0, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0, 0.05, 0.05, 0, 0.05, 0.05, 0.05, 0]}
      noise_per_m: {per_field: [0.02, 0.02, 0, 0.02, 0.02, 0.02, 0, 0.02, 0.02, 0.02, 0.02, 0, 0.02, 0, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0.02, 0, 0.02, 0.02, 0, 0.02, 0.02, 0.02, 0]}
    yellow: {fov: 360}
  radio:
    blue:
      quality: {per_field: [0, 0.5, 1, 1, 0.5, 0, 1, 0.75, 1, 0.25, 0.75, 1, 0, 1, 0.25, 0, 0.75, 0.5, 1, 0.5, 0.25, 0.25, 0.75, 0.5, 1, 1, 0.25, 1, 1, 0, 0.75, 1]}
    yellow: {quality: 1.0}
  reward:
    goal: 1.0
    ball_progress: 0.05
eval_env:                    # evaluations at full information (the layout of training)
  sensing: {blue: {fov: 360, noise_base: 0, noise_per_m: 0}}
  radio: {blue: {quality: 1.0}}
learning_rate: 1.0e-4
n_steps: 128                 # x 160 slots = 20,480 timesteps per rollout
batch_size: 4096
n_epochs: 4
gamma: 0.99
gae_lambda: 0.95
clip_range: 0.1
ent_coef: 0.001
vf_coef: 0.5
max_grad_norm: 0.5
net_arch: [128, 128]
eval_every: 500_000
eval_matches: 16             # 8 as blue, 8 as yellow
eval_duration: 60.0
checkpoint_every: 200_000
pool_size: 8
raw_bench_seconds: 5.0
