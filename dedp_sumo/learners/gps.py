"""GPS: guided policy search with iLQR on a fluid model of the DEDP.

**Fluid model** (the paper's "differential equations" approximation): the state
``s = (x, departed)`` evolves deterministically by its expected events *evaluated at
the state itself*, ``x' = x - out(F) + in(F)`` with ``F`` the event flows of
:func:`dedp_sumo.simulate.dynamics.event_rates` (the sampler's own rate law).  EP
instead propagates distributions; the fluid model is the cruder, Taylor-style
approximation that GPS is meant to use.

**iLQR** (Li & Todorov 2004) on the fluid model, in the unconstrained controls ``z``
with residual actions ``a = tanh(z)`` (see :mod:`dedp_sumo.env`).  No sound iLQR
library installs here, so it is written on torch autograd: the Jacobians
``A_t = df/ds``, ``B_t = df/dz`` are batched over all steps (one backward pass per
state dimension).  The cost is ``-sum_t w_t . x_t`` (per individual) plus the GPS
penalty ``nu/2 |tanh(z_t) - pi(s_t)|^2`` that keeps the trajectory near the global
policy ``pi``; its curvature is the Gauss-Newton one, and the reward is linear, so
the quadratic model is exactly iLQR's.  The backward pass is regularised with ``mu I``
on ``Q_uu`` (Levenberg-Marquardt; ``mu`` adapts) and the forward pass uses a line
search on the true cost.  :func:`cost_gradient` is the adjoint gradient that the
backward pass uses (tests check it against finite differences).

**Supervised policy**: a five-layer :class:`~dedp_sumo.learners.common.PolicyNet`
(as in the paper) is fit by least squares to the actions of iLQR's local controller
``tanh(z_t + K_t (s - s_t))`` on the fluid trajectory and on sampler runs of that
controller (the GPS trick: the local controller labels the states the real, noisy
dynamics visit).  One epoch = one iLQR iteration + one policy fit.

Memory and time grow as ``H n_s^2`` (Jacobians) and ``H n_s^3`` (backward pass)
with ``n_s`` = locations + departure controls: fine for SynthTown, infeasible for a
Berlin-size model, where :class:`GPS` refuses with a ``ConfigError``.
"""
from __future__ import annotations

from dataclasses import dataclass

import torch

from dedp_sumo.learners.common import ActionPolicy, EPViewPolicy, PolicyNet, rollout
from dedp_sumo.learners.task import DedpTask
from dedp_sumo.errors import ConfigError
from dedp_sumo.simulate.dynamics import event_rates, move_counts

F64 = torch.float64


class FluidModel:
    """Deterministic mean dynamics and the GPS cost on one task (float64)."""

    def __init__(self, task: DedpTask, policy: PolicyNet | None = None, nu: float = 0.0):
        if task.cm.dtype != F64:  # derivatives and line searches want float64
            task = DedpTask(task.model, task.control_kinds, task.action_mode, task.scale, device=task.cm.device, dtype=F64)
        self.task, self.policy, self.nu = task, policy, nu
        self.M, self.n_dep, self.n_a, self.H = task.M, task.n_dep, task.act_dim, task.H
        self.n_s = self.M + self.n_dep
        cm = task.cm
        self.w = (cm.reward.to(F64) / max(task.population, 1.0))  # [M, H+1] per individual
        x0, d0 = task.initial(1)
        self.s0 = torch.cat([x0, d0], 1)[0].to(F64)

    def step(self, t, s: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        """``s`` [B, n_s], ``z`` [B, n_a] -> next state [B, n_s]; ``t`` int or [B]."""
        task, cm = self.task, self.task.cm
        x, d = s[:, : self.M], s[:, self.M:]
        ctrl = task.controls(t, x, d, torch.tanh(z))
        F = event_rates(cm, task.engine.dep_of_loc, x, ctrl).F
        leave, arrive = move_counts(cm, F)
        dep = torch.zeros_like(d).index_add(1, task.engine.dep_events_ctrl, F[:, task.engine.dep_events])
        return torch.cat([x - leave + arrive, d + dep], 1)

    def target(self, t, s: torch.Tensor) -> torch.Tensor:
        """The global policy's action at ``s`` (zeros without a policy)."""
        if self.policy is None or self.nu == 0.0:
            return torch.zeros(s.shape[0], self.n_a, dtype=F64)
        dt = next(self.policy.parameters()).dtype
        return self.policy(self.task.features(t, s[:, : self.M], s[:, self.M:]).to(dt)).to(F64)

    def rollout(self, z: torch.Tensor, ref: "Plan | None" = None, K: torch.Tensor | None = None, k: torch.Tensor | None = None,
                alpha: float = 1.0) -> "Plan":
        """Open loop (``z``), or the iLQR update ``z_t + alpha k_t + K_t (s_t - ref.s_t)``."""
        s = self.s0
        ss, zs = [s], []
        for t in range(self.H):
            zt = z[t] if ref is None else ref.z[t] + alpha * k[t] + K[t] @ (s - ref.s[t])
            s = self.step(t, s[None, :], zt[None, :])[0]
            ss.append(s)
            zs.append(zt)
        S, Z = torch.stack(ss), torch.stack(zs)
        return Plan(S, Z, float(self.cost(S, Z).detach()))

    def cost(self, S: torch.Tensor, Z: torch.Tensor) -> torch.Tensor:
        """-(reward per individual) over the horizon + the policy penalty."""
        t = torch.arange(self.H + 1)
        c = -(S[:, : self.M] * self.w[:, t].T).sum()
        if self.nu:
            r = torch.tanh(Z) - self.target(torch.arange(self.H), S[:-1])
            c = c + 0.5 * self.nu * (r * r).sum()
        return c

    def linearize(self, plan: "Plan"):
        """A [H, n_s, n_s], B [H, n_s, n_a] and the cost's derivatives along ``plan``."""
        H, n_s, n_a = self.H, self.n_s, self.n_a
        S = plan.s[:-1].detach().clone().requires_grad_(True)
        Z = plan.z.detach().clone().requires_grad_(True)
        t = torch.arange(H)
        out = self.step(t, S, Z)
        A = torch.zeros(H, n_s, n_s, dtype=F64)
        B = torch.zeros(H, n_s, n_a, dtype=F64)
        for i in range(n_s):
            gs, gz = torch.autograd.grad(out[:, i].sum(), (S, Z), retain_graph=i < n_s - 1, allow_unused=True)
            if gs is not None:
                A[:, i, :] = gs
            if gz is not None:
                B[:, i, :] = gz
        # state cost: -w_t . x_t at every t >= 1 (index t of plan.s); t = 0 is fixed
        lx = torch.zeros(H + 1, n_s, dtype=F64)
        lx[:, : self.M] = -self.w.T
        lu = torch.zeros(H, n_a, dtype=F64)
        lxx = torch.zeros(H, n_s, n_s, dtype=F64)
        luu = torch.zeros(H, n_a, n_a, dtype=F64)
        lux = torch.zeros(H, n_a, n_s, dtype=F64)
        if self.nu and self.policy is not None:
            Sd = plan.s[:-1].detach().clone().requires_grad_(True)
            pi = self.target(t, Sd)
            Js = torch.zeros(H, n_a, n_s, dtype=F64)  # d pi / d s
            for j in range(n_a):
                g, = torch.autograd.grad(pi[:, j].sum(), Sd, retain_graph=j < n_a - 1, allow_unused=True)
                if g is not None:
                    Js[:, j, :] = g
            pi = pi.detach()
            th = torch.tanh(plan.z)
            r = th - pi
            Jz = 1 - th * th  # diagonal of d tanh(z) / dz
            nu = self.nu
            lu = nu * Jz * r
            lx[:H] = lx[:H] - nu * torch.einsum("hj,hjs->hs", r, Js)
            luu = nu * torch.diag_embed(Jz * Jz)
            lxx = nu * torch.einsum("hjs,hjr->hsr", Js, Js)
            lux = -nu * Jz[:, :, None] * Js
        return A, B, lx, lu, lxx, luu, lux


@dataclass
class Plan:
    s: torch.Tensor  # [H+1, n_s]
    z: torch.Tensor  # [H, n_a]
    cost: float


def cost_gradient(fluid: FluidModel, plan: Plan, lin=None) -> torch.Tensor:
    """dJ/dz_t of the open-loop cost along ``plan`` by the adjoint recursion [H, n_a]."""
    A, B, lx, lu, *_ = lin if lin is not None else fluid.linearize(plan)
    lam = lx[fluid.H]
    g = torch.zeros_like(plan.z)
    for t in range(fluid.H - 1, -1, -1):
        g[t] = lu[t] + B[t].T @ lam
        lam = lx[t] + A[t].T @ lam
    return g


@dataclass
class ILQRStep:
    plan: Plan
    K: torch.Tensor  # [H, n_a, n_s] feedback gains
    accepted: bool
    alpha: float
    mu: float
    expected: float  # predicted cost change


def ilqr_step(fluid: FluidModel, plan: Plan, mu: float = 1e-2, mu_min: float = 1e-6, retries: int = 3,
              alphas=(1.0, 0.5, 0.25, 0.1, 0.03)) -> ILQRStep:
    """One iLQR iteration: linearise, backward pass, line search; when no step size
    lowers the cost, ``mu`` grows tenfold and the backward pass is redone (at most
    ``retries`` times; then the plan is kept, which is what happens at a local optimum)."""
    lin = fluid.linearize(plan)
    A, B, lx, lu, lxx, luu, lux = lin
    H, n_a, n_s = fluid.H, fluid.n_a, fluid.n_s
    eye = torch.eye(n_a, dtype=F64)
    plan = Plan(plan.s, plan.z, float(fluid.cost(plan.s, plan.z).detach()))  # the penalty's policy may have changed
    mu_in = mu
    for _ in range(retries + 1):
        k = torch.zeros(H, n_a, dtype=F64)
        K = torch.zeros(H, n_a, n_s, dtype=F64)
        Vx, Vxx = lx[H].clone(), torch.zeros(n_s, n_s, dtype=F64)
        d1 = d2 = 0.0
        for t in range(H - 1, -1, -1):
            At, Bt = A[t], B[t]
            Qx = lx[t] + At.T @ Vx
            Qu = lu[t] + Bt.T @ Vx
            VB = Vxx @ Bt
            Qxx = lxx[t] + At.T @ Vxx @ At
            Quu = luu[t] + Bt.T @ VB + mu * eye
            Qux = lux[t] + VB.T @ At
            L = torch.linalg.cholesky(0.5 * (Quu + Quu.T))
            kt = -torch.cholesky_solve(Qu[:, None], L)[:, 0]
            Kt = -torch.cholesky_solve(Qux, L)
            k[t], K[t] = kt, Kt
            d1 += float(kt @ Qu)
            d2 += float(0.5 * kt @ (Quu - mu * eye) @ kt)
            Vx = Qx + Kt.T @ (Quu - mu * eye) @ kt + Kt.T @ Qu + Qux.T @ kt
            Vxx = Qxx + Kt.T @ (Quu - mu * eye) @ Kt + Kt.T @ Qux + Qux.T @ Kt
            Vxx = 0.5 * (Vxx + Vxx.T)
        for alpha in alphas:
            new = fluid.rollout(plan.z, ref=plan, K=K, k=k, alpha=alpha)
            expected = alpha * d1 + alpha * alpha * d2
            if new.cost < plan.cost and (expected >= 0 or (new.cost - plan.cost) / expected > 1e-4):
                return ILQRStep(new, K, True, alpha, max(mu / 2, mu_min), expected)
        mu *= 10
    return ILQRStep(plan, torch.zeros(H, n_a, n_s, dtype=F64), False, 0.0, mu_in * 10, 0.0)


@dataclass(frozen=True)
class GPSConfig:
    hidden: int = 64
    layers: int = 5  # the paper's GPS policy network
    nu: float = 0.01  # weight of the penalty tying the trajectory to the global policy
    mu0: float = 1e-2
    ilqr_iters: int = 1  # iLQR iterations per epoch
    runs: int = 4  # sampler runs of the local controller per epoch (states for the fit)
    policy_runs: int = 4  # sampler runs of the global policy per epoch (states for the fit)
    fit_steps: int = 200
    fit_batch: int = 1024
    lr: float = 1e-3
    max_jacobian_bytes: float = 2e9


def check_size(task: DedpTask, config: "GPSConfig") -> None:
    """Refuse models whose iLQR Jacobians do not fit (ConfigError), before any work."""
    n_s = task.M + task.n_dep
    need = task.H * n_s * (n_s + task.act_dim) * 8
    if need > config.max_jacobian_bytes:
        raise ConfigError(
            f"gps on {task.model.name}: iLQR's Jacobians need {need / 1e9:.1f} GB ({task.H} steps x {n_s} states, "
            f"limit {config.max_jacobian_bytes / 1e9:.0f} GB); run --methods without gps for a model this size")


class GPS:
    name = "gps"

    def __init__(self, task: DedpTask, config: GPSConfig = GPSConfig(), seed: int = 0):
        self.task, self.config = task, config
        n_s = task.M + task.n_dep
        check_size(task, config)
        torch.manual_seed(seed)
        self.net = PolicyNet(task.obs_dim, task.act_dim, config.hidden, config.layers, dtype=task.cm.dtype)
        self.opt = torch.optim.Adam(self.net.parameters(), lr=config.lr)
        self.gen = torch.Generator(device=task.cm.device).manual_seed(seed)
        self.fluid = FluidModel(task, self.net, config.nu)
        self.plan = self.fluid.rollout(torch.zeros(task.H, task.act_dim, dtype=F64))
        self.K = torch.zeros(task.H, task.act_dim, n_s, dtype=F64)
        self.mu = config.mu0

    def act(self, feats: torch.Tensor) -> torch.Tensor:
        return self.net(feats)

    def local_action(self, t: int, x: torch.Tensor, d: torch.Tensor) -> torch.Tensor:
        s = torch.cat([x, d], 1).to(F64)
        z = self.plan.z[t][None, :] + (s - self.plan.s[t][None, :]) @ self.K[t].T
        return torch.tanh(z).to(x.dtype)

    def epoch(self) -> dict:
        task, cfg = self.task, self.config
        for _ in range(cfg.ilqr_iters):
            st = ilqr_step(self.fluid, self.plan, self.mu)
            self.mu = st.mu
            if st.accepted:
                self.plan, self.K = st.plan, st.K
        # states: the fluid trajectory, runs of the local controller, and runs of the
        # global policy itself (so that it learns the states it visits, DAgger-style);
        # labels: always the local controller's action at the state
        H = task.H
        local = rollout(task, lambda t, f, x, d: self.local_action(t, x, d), cfg.runs, self.gen)
        own = rollout(task, lambda t, f, x, d: self.net(f), cfg.policy_runs, self.gen) if cfg.policy_runs else None
        xs, ds, ts = [self.plan.s[:-1, : task.M].to(task.cm.dtype)], [self.plan.s[:-1, task.M:].to(task.cm.dtype)], [torch.arange(H)]
        for roll in (local, own):
            if roll is not None:
                R = roll.x.shape[1]
                xs.append(roll.x[:-1].reshape(H * R, -1))
                ds.append(roll.departed[:-1].reshape(H * R, -1))
                ts.append(torch.arange(H).repeat_interleave(R))
        xs, ds, ts = torch.cat(xs), torch.cat(ds), torch.cat(ts)
        with torch.no_grad():
            s_ref = self.plan.s[ts]
            z = self.plan.z[ts] + torch.einsum("bas,bs->ba", self.K[ts], torch.cat([xs, ds], 1).to(F64) - s_ref)
            targets = torch.tanh(z).to(task.cm.dtype)
        feats = task.features(ts, xs, ds)
        n = feats.shape[0]
        for _ in range(cfg.fit_steps):
            idx = torch.randint(0, n, (min(cfg.fit_batch, n),), generator=self.gen)
            loss = ((self.net(feats[idx]) - targets[idx]) ** 2).mean()
            self.opt.zero_grad()
            loss.backward()
            self.opt.step()
        w = task.cm.reward.to(F64)
        fluid_value = float((self.plan.s[:, : task.M] * w.T).sum())
        return {"train_value": fluid_value, "fit_loss": float(loss.detach())}

    def sampler_policy(self):
        return ActionPolicy(self.task, self.act)

    def ep_policy(self):
        return EPViewPolicy(self.task, self.act)

    def local_policy(self):
        """iLQR's time-varying local controller (not a global policy), for diagnosis:
        how much of the gap to the global policy is the supervised fit's."""
        gps = self

        class Local:
            batched = True

            def __call__(self, t, x, d):
                return gps.task.controls(t, x, d, gps.local_action(t, x, d))

        return Local()
