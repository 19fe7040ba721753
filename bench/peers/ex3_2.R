## Example 3.2 closed loop (docs/theory.md §1a, §5) solved with deSolve::dede, the DDE solver an R
## user would pick.  Two right-hand sides of the same model:
##   rhs=r  an R function, lagged states from deSolve's R `lagvalue()`
##   rhs=c  bench/peers/ex3_2_model.c, compiled with R CMD SHLIB (see Makefile), lagged states
##          from deSolve's C callable `lagvalue` (the "compiledCode" vignette's dede interface)
##
## Usage (key=value arguments, all optional):
##   Rscript ex3_2.R rhs=c horizon=200 rtol=1e-10 atol=1e-12 method=lsoda repeats=5 \
##           out=theta_hat.csv grid=1 grid_origin=zero start=dm lib=build/peers/ex3_2_model.so \
##           summary=timings.csv group=deSolve-C-lsoda
## Prints one line of key=value results (wall and CPU time of the dede() call only: R start-up,
## dyn.load and CSV writing excluded).  Writes t,theta_hat_1,theta_hat_2 on the grid
## 0, grid, 2 grid, ..., horizon (grid_origin=dm: D_M + m grid; times_file=CSV: that CSV's t).  summary= appends one CSV row (group, settings, times, out) that
## compare.py --timings reads; group defaults to deSolve-<R|C>-<method>.
suppressPackageStartupMessages(library(deSolve))

args <- list(rhs = "c", horizon = "200", rtol = "1e-10", atol = "1e-12", method = "lsoda",
             repeats = "1", out = "", grid = "1", start = "dm", lib = "", mxhist = "100000",
             interpol = "1", hmax = "0", summary = "", group = "", grid_origin = "zero",
             times_file = "")
for (a in commandArgs(trailingOnly = TRUE)) {
  kv <- strsplit(a, "=", fixed = TRUE)[[1]]
  if (length(kv) != 2 || !(kv[1] %in% names(args)))
    stop("bad argument '", a, "'; known keys: ", paste(names(args), collapse = ", "))
  args[[kv[1]]] <- kv[2]
}
num <- function(key) {
  v <- suppressWarnings(as.numeric(args[[key]]))
  if (is.na(v) || !is.finite(v)) stop("argument ", key, " must be a finite number")
  v
}
horizon <- num("horizon"); rtol <- num("rtol"); atol <- num("atol"); grid <- num("grid")
repeats <- as.integer(num("repeats")); mxhist <- num("mxhist"); interpol <- num("interpol")
hmax <- num("hmax")
if (horizon <= 0 || grid <= 0 || repeats < 1) stop("horizon, grid, repeats must be positive")

## ---- Example 3.2 (docs/theory.md §5, campaigns/paper/ex3_2_theorem1.toml) ----
p <- list(H = matrix(c(2, 0, 0, 2), 2, 2, byrow = TRUE), theta_star = c(0, 0), Q_star = 0,
          k = c(-0.003, -0.003), a = c(0.3, 0.3), eps = 0.25, D = 1, Din = c(0.5, 1.0),
          mu = 0.005, nu = 1, theta_hat0 = c(0.5, -0.5))
p$rho <- p$mu * p$eps                      # eq21a
p$omega <- 2 * pi * (1:2) / p$eps          # A5
p$DM <- max(p$Din) + p$D + p$rho           # D_M
t_start <- switch(args$start, dm = p$DM, zero = 0, stop("start must be dm or zero"))

## Order = the #defines of ex3_2_model.c.
peer_parms_vector <- function(p, t_hist) {
  c(t(p$H), p$theta_star, p$Q_star, p$k, p$a, p$eps, p$D, p$Din, p$rho, p$nu, p$DM, t_hist,
    p$theta_hat0)
}

## R right-hand side: the same formulas as derivs() in ex3_2_model.c.
make_rhs_r <- function(p, t_hist) {
  H <- p$H; ths <- p$theta_star; Qs <- p$Q_star; a <- p$a; om <- p$omega; D <- p$D
  rho <- p$rho; nu <- p$nu; DM <- p$DM; th0 <- p$theta_hat0
  gain <- p$k * 2 / a                      # k_i M_i(t) = gain_i sin(ω_i t)
  lagged_output <- function(t, din) {
    tm <- t - din                          # measurement time
    tau <- tm - D - rho * sin(nu * tm)     # plant time, D + ΔD(tm) earlier
    th_hat <- if (tau > t_hist) lagvalue(tau) else th0
    e <- th_hat + a * sin(om * tau) - ths
    Qs + 0.5 * sum(e * (H %*% e))          # eq1
  }
  function(t, y, parms) {
    if (t < DM) return(list(c(0, 0)))
    list(gain * sin(om * t) * c(lagged_output(t, p$Din[1]), lagged_output(t, p$Din[2])))
  }
}

## grid_origin=zero: 0, grid, ..., horizon.  grid_origin=dm: D_M + m grid within [0, horizon],
## the times esv's trajectory.csv holds (its steps are t_k = D_M + k dt; --stride s gives
## grid = s dt), so the two compare without interpolation.
if (args$grid_origin == "zero") {
  grid_t <- seq(0, horizon, by = grid)
  if (abs(tail(grid_t, 1) - horizon) > 1e-9 * horizon) grid_t <- c(grid_t, horizon)
} else if (args$grid_origin == "dm") {
  grid_t <- p$DM + grid * seq(ceiling(-p$DM / grid - 1e-9), floor((horizon - p$DM) / grid + 1e-9))
} else stop("grid_origin must be zero or dm")
## times_file=CSV: output exactly at that CSV's `t` column (e.g. esv's trajectory.csv), t <= horizon.
if (nzchar(args$times_file)) {
  tt <- read.csv(args$times_file)$t
  if (is.null(tt) || length(tt) == 0 || any(!is.finite(tt)) || is.unsorted(tt, strictly = TRUE))
    stop("times_file ", args$times_file, ": needs an increasing finite column t")
  grid_t <- tt[tt >= 0 & tt <= horizon * (1 + 1e-12)]
}
times <- c(t_start, grid_t[grid_t > t_start])

if (args$rhs == "c") {
  lib <- if (nzchar(args$lib)) args$lib else
    file.path(dirname(sub("^--file=", "", grep("^--file=", commandArgs(), value = TRUE))),
              "..", "..", "build", "peers", paste0("ex3_2_model", .Platform$dynlib.ext))
  if (!file.exists(lib)) stop("compiled model ", lib, " not found: run `make -C bench/peers`")
  dyn.load(lib)
  solve_once <- function() {
    dede(y = p$theta_hat0, times = times, func = "derivs", parms = peer_parms_vector(p, t_start),
         dllname = "ex3_2_model", initfunc = "initmod", nout = 0, method = args$method,
         rtol = rtol, atol = atol, hmax = hmax, maxsteps = 1e7,
         control = list(mxhist = mxhist, interpol = interpol))
  }
} else if (args$rhs == "r") {
  rhs <- make_rhs_r(p, t_start)
  solve_once <- function() {
    dede(y = p$theta_hat0, times = times, func = rhs, parms = NULL, method = args$method,
         rtol = rtol, atol = atol, hmax = hmax, maxsteps = 1e7,
         control = list(mxhist = mxhist, interpol = interpol))
  }
} else stop("rhs must be r or c")

walls <- numeric(repeats); cpus <- numeric(repeats)
for (r in seq_len(repeats)) {
  t0 <- proc.time()
  out <- solve_once()
  dt <- proc.time() - t0
  walls[r] <- dt[["elapsed"]]
  cpus[r] <- dt[["user.self"]] + dt[["sys.self"]]  # robust to other load on a shared machine
}
ist <- attr(out, "istate")
if (is.null(ist) || ist[1] < 0 || nrow(out) != length(times))
  stop("dede failed: istate = ", paste(ist, collapse = " "))

## Grid points before the start of the integration hold θ̂0 (the estimator is off).
before <- grid_t[grid_t < t_start]
on_grid <- unname(as.matrix(out[, 1:3]))
if (!(t_start %in% grid_t)) on_grid <- on_grid[-1, , drop = FALSE]
res <- if (length(before) == 0) on_grid else
  rbind(cbind(before, matrix(p$theta_hat0, length(before), 2, byrow = TRUE)), on_grid)
colnames(res) <- c("t", "theta_hat_1", "theta_hat_2")
if (nzchar(args$out)) {
  writeLines(c("t,theta_hat_1,theta_hat_2",
               sprintf("%.17g,%.17g,%.17g", res[, 1], res[, 2], res[, 3])), args$out)
}
steps <- ist[2]; fevals <- ist[3]
if (nzchar(args$summary)) {
  group <- if (nzchar(args$group)) args$group else
    sprintf("deSolve-%s-%s", toupper(args$rhs), args$method)
  row <- sprintf("%s,%s,%s,%.3g,%.3g,%g,%d,%.6g,%.6g,%.6g,%d,%d,%s", group, args$rhs, args$method,
                 rtol, atol, horizon, repeats, median(walls), min(walls), median(cpus), steps,
                 fevals, args$out)
  if (!file.exists(args$summary))
    writeLines(paste0("group,rhs,method,rtol,atol,horizon,repeats,wall_s_median,wall_s_min,cpu_s_median,",
                      "steps,fevals,out"), args$summary)
  cat(row, "\n", file = args$summary, append = TRUE, sep = "")
}
cat(sprintf(paste0("peer=deSolve_dede rhs=%s method=%s rtol=%g atol=%g horizon=%g repeats=%d ",
                   "wall_s_median=%.6g wall_s_min=%.6g cpu_s_median=%.6g steps=%d fevals=%d ns_per_step=%.4g ",
                   "theta_hat_end=%.15g,%.15g\n"),
            args$rhs, args$method, rtol, atol, horizon, repeats, median(walls), min(walls),
            median(cpus),
            steps, fevals, 1e9 * median(walls) / steps, res[nrow(res), 2], res[nrow(res), 3]))
