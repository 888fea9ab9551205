# Learn CAMBADA's coordination layer (roles) for 5v5 (the MSL team size) against kiddie
# soccer (chase), on top of CAMBADA: the extra action "auto" (role_auto) keeps CAMBADA's own
# choice for a robot, so the policy learns where overriding CAMBADA's roles pays; the role
# layer protects CAMBADA's lay-off-and-volley set play from overrides (protect_volley).
# Sized for under one hour on 2 shared cores: ~3,400 robot decisions/s raw at 5v5, ~2,300
# overall: 4M steps in ~30 min. Measured (seed 0, 30 min): 100 x 180 s vs chase 96-2-2 (+2.69),
# vs CAMBADA 38-24-38 (-0.02 [-0.31, +0.27]) (agents/policies/role_5v5_vs_chase.zip).
action_level: role
algo: maskable_ppo
team_size: 5
opponent: chase
seed: 0
auto_prior: 0.8           # the policy starts as CAMBADA: "auto" with probability 0.8
total_steps: 4_000_000       # SB3 timesteps = robot decisions (one per robot per 0.2 s of play)
num_fields: 32               # 160 SB3 slots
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
n_steps: 128                 # x 160 slots = 20,480 timesteps per rollout
batch_size: 2048
n_epochs: 10
gamma: 0.99                  # per 0.2 s step: a 20 s horizon
gae_lambda: 0.95
clip_range: 0.2
ent_coef: 0.001              # small: the entropy bonus pushes the policy away from "auto"
vf_coef: 0.5
max_grad_norm: 0.5
net_arch: [128, 128]
eval_every: 500_000
eval_matches: 8              # 4 as blue, 4 as yellow
eval_duration: 60.0
checkpoint_every: 200_000
raw_bench_seconds: 5.0
