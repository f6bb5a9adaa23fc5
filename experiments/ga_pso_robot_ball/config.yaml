study: ga_pso_robot_ball
description: >
  MSc thesis (Complex Adaptive Systems) "Particle swarm optimization of artificial neural networks
  for autonomous robots": GA vs PSO tuning a CTRNN controller of a two-wheeled robot that must reach
  a central transmitter among four bouncing balls (Jarsim, an ARSim port), plus the XOR check.
conditions:
  ga_pc07_pm001_n2:
    description: Table 7.1 cell Pc=0.7, Pm=0.01, N=2 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 2, pc: 0.7, pm: 0.01, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc07_pm001_n9:
    description: Table 7.1 cell Pc=0.7, Pm=0.01, N=9 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 9, pc: 0.7, pm: 0.01, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc07_pm001_n15:
    description: Table 7.1 cell Pc=0.7, Pm=0.01, N=15 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 15, pc: 0.7, pm: 0.01, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc07_pm001_n30:
    description: Table 7.1 cell Pc=0.7, Pm=0.01, N=30 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 30, pc: 0.7, pm: 0.01, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc05_pm005_n2:
    description: Table 7.1 cell Pc=0.5, Pm=0.05, N=2 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 2, pc: 0.5, pm: 0.05, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc05_pm005_n9:
    description: Table 7.1 cell Pc=0.5, Pm=0.05, N=9 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 9, pc: 0.5, pm: 0.05, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc05_pm005_n15:
    description: Table 7.1 cell Pc=0.5, Pm=0.05, N=15 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 15, pc: 0.5, pm: 0.05, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc05_pm005_n30:
    description: Table 7.1 cell Pc=0.5, Pm=0.05, N=30 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 30, pc: 0.5, pm: 0.05, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc05_pm010_n2:
    description: Table 7.1 cell Pc=0.5, Pm=0.10, N=2 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 2, pc: 0.5, pm: 0.10, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc05_pm010_n9:
    description: Table 7.1 cell Pc=0.5, Pm=0.10, N=9 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 9, pc: 0.5, pm: 0.10, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc05_pm010_n15:
    description: Table 7.1 cell Pc=0.5, Pm=0.10, N=15 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 15, pc: 0.5, pm: 0.10, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc05_pm010_n30:
    description: Table 7.1 cell Pc=0.5, Pm=0.10, N=30 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 30, pc: 0.5, pm: 0.10, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc01_pm020_n2:
    description: Table 7.1 cell Pc=0.1, Pm=0.20, N=2 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 2, pc: 0.1, pm: 0.20, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc01_pm020_n9:
    description: Table 7.1 cell Pc=0.1, Pm=0.20, N=9 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 9, pc: 0.1, pm: 0.20, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc01_pm020_n15:
    description: Table 7.1 cell Pc=0.1, Pm=0.20, N=15 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 15, pc: 0.1, pm: 0.20, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc01_pm020_n30:
    description: Table 7.1 cell Pc=0.1, Pm=0.20, N=30 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 30, pc: 0.1, pm: 0.20, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc01_pm005_n2:
    description: Table 7.1 cell Pc=0.1, Pm=0.05, N=2 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 2, pc: 0.1, pm: 0.05, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc01_pm005_n9:
    description: Table 7.1 cell Pc=0.1, Pm=0.05, N=9 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 9, pc: 0.1, pm: 0.05, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc01_pm005_n15:
    description: Table 7.1 cell Pc=0.1, Pm=0.05, N=15 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 15, pc: 0.1, pm: 0.05, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc01_pm005_n30:
    description: Table 7.1 cell Pc=0.1, Pm=0.05, N=30 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 30, pc: 0.1, pm: 0.05, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc01_pminvn2_n2:
    description: Table 7.1 cell Pc=0.1, Pm=1/N^2, N=2 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 2, pc: 0.1, pm: "1/N^2", elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc01_pminvn2_n9:
    description: Table 7.1 cell Pc=0.1, Pm=1/N^2, N=9 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 9, pc: 0.1, pm: "1/N^2", elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc01_pminvn2_n15:
    description: Table 7.1 cell Pc=0.1, Pm=1/N^2, N=15 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 15, pc: 0.1, pm: "1/N^2", elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  ga_pc01_pminvn2_n30:
    description: Table 7.1 cell Pc=0.1, Pm=1/N^2, N=30 (N read as hidden units)
    method: ga
    method_params: {network: ctrnn, hidden: 30, pc: 0.1, pm: "1/N^2", elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c05_c05_w00:
    description: Table 7.2 cell C1=0.5, C2=0.5, w=0.0 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 0.5, inertia: 0.0, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c05_c05_w04:
    description: Table 7.2 cell C1=0.5, C2=0.5, w=0.4 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 0.5, inertia: 0.4, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c05_c05_w09:
    description: Table 7.2 cell C1=0.5, C2=0.5, w=0.9 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 0.5, inertia: 0.9, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c05_c05_wdecay:
    description: Table 7.2 cell C1=0.5, C2=0.5, w=decay (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 0.5, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c05_c15_w00:
    description: Table 7.2 cell C1=0.5, C2=1.5, w=0.0 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 1.5, inertia: 0.0, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c05_c15_w04:
    description: Table 7.2 cell C1=0.5, C2=1.5, w=0.4 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 1.5, inertia: 0.4, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c05_c15_w09:
    description: Table 7.2 cell C1=0.5, C2=1.5, w=0.9 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 1.5, inertia: 0.9, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c05_c15_wdecay:
    description: Table 7.2 cell C1=0.5, C2=1.5, w=decay (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 1.5, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c05_c20_w00:
    description: Table 7.2 cell C1=0.5, C2=2.0, w=0.0 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 2.0, inertia: 0.0, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c05_c20_w04:
    description: Table 7.2 cell C1=0.5, C2=2.0, w=0.4 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 2.0, inertia: 0.4, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c05_c20_w09:
    description: Table 7.2 cell C1=0.5, C2=2.0, w=0.9 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 2.0, inertia: 0.9, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c05_c20_wdecay:
    description: Table 7.2 cell C1=0.5, C2=2.0, w=decay (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 2.0, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c15_c05_w00:
    description: Table 7.2 cell C1=1.5, C2=0.5, w=0.0 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 1.5, c2: 0.5, inertia: 0.0, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c15_c05_w04:
    description: Table 7.2 cell C1=1.5, C2=0.5, w=0.4 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 1.5, c2: 0.5, inertia: 0.4, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c15_c05_w09:
    description: Table 7.2 cell C1=1.5, C2=0.5, w=0.9 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 1.5, c2: 0.5, inertia: 0.9, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c15_c05_wdecay:
    description: Table 7.2 cell C1=1.5, C2=0.5, w=decay (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 1.5, c2: 0.5, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c15_c15_w00:
    description: Table 7.2 cell C1=1.5, C2=1.5, w=0.0 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 1.5, c2: 1.5, inertia: 0.0, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c15_c15_w04:
    description: Table 7.2 cell C1=1.5, C2=1.5, w=0.4 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 1.5, c2: 1.5, inertia: 0.4, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c15_c15_w09:
    description: Table 7.2 cell C1=1.5, C2=1.5, w=0.9 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 1.5, c2: 1.5, inertia: 0.9, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c15_c15_wdecay:
    description: Table 7.2 cell C1=1.5, C2=1.5, w=decay (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 1.5, c2: 1.5, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c15_c20_w00:
    description: Table 7.2 cell C1=1.5, C2=2.0, w=0.0 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 1.5, c2: 2.0, inertia: 0.0, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c15_c20_w04:
    description: Table 7.2 cell C1=1.5, C2=2.0, w=0.4 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 1.5, c2: 2.0, inertia: 0.4, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c15_c20_w09:
    description: Table 7.2 cell C1=1.5, C2=2.0, w=0.9 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 1.5, c2: 2.0, inertia: 0.9, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c15_c20_wdecay:
    description: Table 7.2 cell C1=1.5, C2=2.0, w=decay (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 1.5, c2: 2.0, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c20_c05_w00:
    description: Table 7.2 cell C1=2.0, C2=0.5, w=0.0 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 2.0, c2: 0.5, inertia: 0.0, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c20_c05_w04:
    description: Table 7.2 cell C1=2.0, C2=0.5, w=0.4 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 2.0, c2: 0.5, inertia: 0.4, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c20_c05_w09:
    description: Table 7.2 cell C1=2.0, C2=0.5, w=0.9 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 2.0, c2: 0.5, inertia: 0.9, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c20_c05_wdecay:
    description: Table 7.2 cell C1=2.0, C2=0.5, w=decay (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 2.0, c2: 0.5, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c20_c15_w00:
    description: Table 7.2 cell C1=2.0, C2=1.5, w=0.0 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 2.0, c2: 1.5, inertia: 0.0, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c20_c15_w04:
    description: Table 7.2 cell C1=2.0, C2=1.5, w=0.4 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 2.0, c2: 1.5, inertia: 0.4, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c20_c15_w09:
    description: Table 7.2 cell C1=2.0, C2=1.5, w=0.9 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 2.0, c2: 1.5, inertia: 0.9, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c20_c15_wdecay:
    description: Table 7.2 cell C1=2.0, C2=1.5, w=decay (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 2.0, c2: 1.5, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c20_c20_w00:
    description: Table 7.2 cell C1=2.0, C2=2.0, w=0.0 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 2.0, c2: 2.0, inertia: 0.0, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c20_c20_w04:
    description: Table 7.2 cell C1=2.0, C2=2.0, w=0.4 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 2.0, c2: 2.0, inertia: 0.4, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c20_c20_w09:
    description: Table 7.2 cell C1=2.0, C2=2.0, w=0.9 (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 2.0, c2: 2.0, inertia: 0.9, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  pso_c20_c20_wdecay:
    description: Table 7.2 cell C1=2.0, C2=2.0, w=decay (5 hidden units)
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 2.0, c2: 2.0, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: grid
  cmp_ga_h2:
    description: Fig 7.3/7.4, GA with the Table 7.3 settings, 2 hidden units
    method: ga
    method_params: {network: ctrnn, hidden: 2, pc: 0.5, pm: 0.05, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: compare
  cmp_pso_h2:
    description: Fig 7.3/7.4, PSO with the Table 7.3 settings, 2 hidden units
    method: pso
    method_params: {network: ctrnn, hidden: 2, c1: 0.5, c2: 0.5, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: compare
  cmp_ga_h5:
    description: Fig 7.3/7.4, GA with the Table 7.3 settings, 5 hidden units
    method: ga
    method_params: {network: ctrnn, hidden: 5, pc: 0.2, pm: 0.10, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: compare
  cmp_pso_h5:
    description: Fig 7.3/7.4, PSO with the Table 7.3 settings, 5 hidden units
    method: pso
    method_params: {network: ctrnn, hidden: 5, c1: 0.5, c2: 0.5, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: compare
  cmp_ga_h10:
    description: Fig 7.3/7.4, GA with the Table 7.3 settings, 10 hidden units
    method: ga
    method_params: {network: ctrnn, hidden: 10, pc: 0.1, pm: 0.05, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: compare
  cmp_pso_h10:
    description: Fig 7.3/7.4, PSO with the Table 7.3 settings, 10 hidden units
    method: pso
    method_params: {network: ctrnn, hidden: 10, c1: 0.5, c2: 0.5, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: compare
  cmp_ga_h20:
    description: Fig 7.3/7.4, GA with the Table 7.3 settings, 20 hidden units
    method: ga
    method_params: {network: ctrnn, hidden: 20, pc: 0.1, pm: 0.05, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: compare
  cmp_pso_h20:
    description: Fig 7.3/7.4, PSO with the Table 7.3 settings, 20 hidden units
    method: pso
    method_params: {network: ctrnn, hidden: 20, c1: 0.5, c2: 0.5, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: compare
  cmp_ga_h30:
    description: Fig 7.3/7.4, GA with the Table 7.3 settings, 30 hidden units
    method: ga
    method_params: {network: ctrnn, hidden: 30, pc: 0.1, pm: 0.05, elitism: 2, pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: compare
  cmp_pso_h30:
    description: Fig 7.3/7.4, PSO with the Table 7.3 settings, 30 hidden units
    method: pso
    method_params: {network: ctrnn, hidden: 30, c1: 0.5, c2: 0.5, inertia: "decay", pop_size: 20}
    task: robot_ball
    task_params: {snapshots: 10, n_balls: 4}
    budget: compare
  xor_ga:
    description: Sec. 6.3, GA tunes a 2-3-1 feed-forward net to solve XOR
    method: ga
    method_params: {network: feedforward, hidden: 3, pc: 0.5, pm: 0.1, elitism: 2, pop_size: 30, target_fitness: 0.984375}
    task: xor
    task_params: {}
    budget: xor
  xor_pso:
    description: Sec. 6.3, PSO tunes a 2-3-1 feed-forward net to solve XOR
    method: pso
    method_params: {network: feedforward, hidden: 3, c1: 1.5, c2: 1.5, inertia: "decay", pop_size: 30, target_fitness: 0.984375}
    task: xor
    task_params: {}
    budget: xor
budgets:
  smoke:
    grid: {runs: 2, max_generations: 2, episodes: 1, max_steps: 30, seeds_per_job: 2}
    compare: {runs: 2, max_generations: 2, episodes: 1, max_steps: 30, seeds_per_job: 2}
    xor: {runs: 2, max_generations: 20, seeds_per_job: 2}
  quick:
    grid: {runs: 10, max_generations: 10, episodes: 2, max_steps: 200, seeds_per_job: 10}
    compare: {runs: 10, max_generations: 20, episodes: 2, max_steps: 200, seeds_per_job: 10}
    xor: {runs: 10, max_generations: 300, seeds_per_job: 10}
  paper:
    grid: {runs: 10, max_generations: 300, episodes: 4, max_steps: 2000, seeds_per_job: 10}
    compare: {runs: 50, max_generations: 300, episodes: 4, max_steps: 2000, seeds_per_job: 10}
    xor: {runs: 10, max_generations: 300, seeds_per_job: 10}
