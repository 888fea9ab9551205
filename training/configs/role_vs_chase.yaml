# Learn CAMBADA's coordination layer (roles) for 3v3 against kiddie soccer (chase),
# on top of CAMBADA: the extra action "auto" (role_auto) keeps CAMBADA's own choice for a
# robot, the policy starts close to CAMBADA (auto_prior) and learns where overriding pays;
# the role layer protects CAMBADA's lay-off-and-volley set play from overrides.
# ~2,000 robot decisions/s overall on 2 cores: 2M steps in ~17 min. Measured (seed 0):
# 100 x 180 s vs chase 69-13-18 (+1.79), vs CAMBADA 12-18-70 (-1.41)
# (agents/policies/role_3v3_vs_chase.zip).
action_level: role
algo: maskable_ppo
team_size: 3
opponent: chase
seed: 0
auto_prior: 0.8              # the policy starts as CAMBADA: "auto" with probability 0.8
total_steps: 2_000_000       # SB3 timesteps = robot decisions (one per robot per 0.2 s of play)
num_fields: 32               # 96 SB3 slots
role_period: 5               # a role is held 5 x 40 ms = 0.2 s
env:
  duration: 120.0            # s per episode (600 decisions per robot)
  role_auto: true            # action 8 = keep CAMBADA's choice
  cambada:
    protect_volley: true     # overrides wait while CAMBADA's volley is live
  reward:
    goal: 1.0
    ball_progress: 0.05      # per m the ball advances towards the opponent goal (potential-like shaping)
learning_rate: 3.0e-4
n_steps: 128                 # x 96 slots = 12,288 timesteps per rollout
batch_size: 1024
n_epochs: 10
gamma: 0.99                  # per 0.2 s step: a 20 s horizon
gae_lambda: 0.95
clip_range: 0.2
ent_coef: 0.001              # small: the entropy bonus pushes the policy away from "auto"
vf_coef: 0.5
max_grad_norm: 0.5
net_arch: [128, 128]
eval_every: 250_000
eval_matches: 8              # 4 as blue, 4 as yellow
eval_duration: 60.0
checkpoint_every: 100_000
raw_bench_seconds: 5.0
