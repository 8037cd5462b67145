function bench_octave(model_file)
% The cost of stepping flexmb from Octave/MATLAB through flexmb_mex (docs/matlab.md, "Speed"):
% one flexmb_mex('step') call per step against N steps in one call, and the Simulink-style
% loop of examples/matlab/pd_loop.m (get_state, the PD law, set_input, step) per step. The
% best of 15 batches of 500 steps, in microseconds per step.
%   octave --no-gui --eval "addpath build/matlab tools; bench_octave models/post_impact_rigid.yaml"
  h = flexmb_mex('load', model_file);
  info = flexmb_mex('info', h);
  i = find(strcmp(info.coords, 'theta1'));
  dt = 0.01; n = 500; b = 15;
  tau = zeros(info.ny, 1); tau(i) = 1;
  flexmb_mex('set_input', h, tau);
  flexmb_mex('step', h, dt, 100);
  c = inf; m = inf; l = inf;
  z = {zeros(info.nq, 1), zeros(info.ny, 1), 0};  % every batch from rest
  for r = 1:b
    flexmb_mex('set_state', h, z{:});
    t0 = tic; flexmb_mex('step', h, dt, n); c = min(c, toc(t0) / n);
    flexmb_mex('set_state', h, z{:});
    t0 = tic; for k = 1:n, flexmb_mex('step', h, dt); end; m = min(m, toc(t0) / n);
    flexmb_mex('set_state', h, z{:});
    t0 = tic;
    for k = 1:n
      [q, qd] = flexmb_mex('get_state', h);
      tau(i) = 50 * (0.3 - q(i)) - 20 * qd(i);
      flexmb_mex('set_input', h, tau);
      flexmb_mex('step', h, dt);
    end
    l = min(l, toc(t0) / n);
  end
  flexmb_mex('free', h);
  printf('%s: C step %.2f us; one flexmb_mex(''step'') call %.2f us (x%.2f); PD loop step %.2f us\n', ...
         info.name, 1e6 * c, 1e6 * m, m / c, 1e6 * l);
end
