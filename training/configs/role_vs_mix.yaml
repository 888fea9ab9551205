# Learn CAMBADA's coordination layer (roles) for 3v3 against a mix: chase on half the fields,
# CAMBADA on the other half (`agents.mix`), so one policy meets both opponents.
# Measured (seed 0, 4M decisions, 51.5 min): 3v3 vs chase 43-32-25 (+0.47 per match), vs
# CAMBADA 24-20-56 (-0.86), 100 matches of 180 s each: between the two specialists.
# Sized for about one hour on 2 shared cores: ~1,400-2,000 robot decisions/s collected,
# ~1,200-1,750 overall with updates and evaluations: 4M steps in ~40-55 min.
action_level: role
algo: maskable_ppo
team_size: 3
opponent: mix:chase+cambada
seed: 0
total_steps: 4_000_000       # SB3 timesteps = robot decisions (one per robot per 0.2 s of play)
num_fields: 32               # 96 SB3 slots
role_period: 5               # a role is held 5 x 40 ms = 0.2 s
env:
  duration: 120.0            # s per episode (600 decisions per robot)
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
ent_coef: 0.01
vf_coef: 0.5
max_grad_norm: 0.5
net_arch: [128, 128]
eval_every: 250_000
eval_matches: 16             # 8 as blue, 8 as yellow (half of each vs chase, half vs CAMBADA)
eval_duration: 60.0
checkpoint_every: 100_000
raw_bench_seconds: 5.0
