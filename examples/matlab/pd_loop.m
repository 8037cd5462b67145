function [t, theta1] = pd_loop(model_file, t_final)
% A Simulink-style closed loop in MATLAB/Octave code on flexmb_mex: a fixed-step plant
% (Gill, dt = 0.01 s) and a PD controller on theta1 (the controller of docs/missions.md,
% tau = 50 (0.3 - theta1) - 20 dtheta1) sampled every step and held (zero-order hold).
%   addpath build/matlab examples/matlab
%   [t, th] = pd_loop('models/post_impact_rigid.yaml', 10); plot(t, th)
  if nargin < 2, t_final = 10; end
  dt = 0.01;
  h = flexmb_mex('load', model_file);          % the plant: model, data, integrator
  cleanup = onCleanup(@() flexmb_mex('free', h));
  info = flexmb_mex('info', h);
  i = find(strcmp(info.coords, 'theta1'));     % the coordinate's index (1-based)
  n = round(t_final / dt);
  t = zeros(n + 1, 1); theta1 = zeros(n + 1, 1);
  tau = zeros(info.ny, 1);
  for k = 0:n
    [q, qd, tk] = flexmb_mex('get_state', h);  % the plant's output: the state
    t(k + 1) = tk; theta1(k + 1) = q(i);
    tau(i) = 50 * (0.3 - q(i)) - 20 * qd(i);   % the controller block
    flexmb_mex('set_input', h, tau);           % held over the next step
    if k < n
      flexmb_mex('step', h, dt);               % the plant block: one fixed step
    end
  end
end
