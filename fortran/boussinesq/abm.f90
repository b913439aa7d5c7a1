! Time stepping of the Boussinesq model (Wei & Kirby 1995; paper eqs. 26-29 and
! Fig. 7): 3rd-order Adams-Bashforth predictor (26)-(27), 4th-order
! Adams-Moulton corrector (28)-(29) iterated until the largest change of eta
! and u between iterates is below tol; the stepped variable is V = U - F1
! (equations.f90), and u is recovered from V by a tridiagonal solve each stage.
module bous_abm
  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite
  use pywrap_kinds, only: dp, ERR_OK, ERR_INPUT, ERR_UNSTABLE, ERR_NOT_CONVERGED, ERR_NAN, &
                          set_error
  use bous_model, only: model_t
  use bous_equations, only: boussinesq_rhs, v_operator, apply_v, solve_v
  use bous_source, only: source_ramp, irregular_source_t, irregular_source_term
  use bous_friction, only: add_bottom_friction
  use bous_breaking, only: update_breaking, add_breaking_diffusion
  use bous_shoreline, only: dispersion_mask, extrapolate_into_dry, update_wet_dry, cap_froude
  use bous_filter, only: shapiro_filter
  use bous_derivatives, only: PARITY_ONE_SIDED, ddx
  implicit none
  private
  public :: advance_model, full_rhs

contains

  ! E and F at one time level with every process added: source and sponge in
  ! the mass equation; friction, breaking and sponge in the momentum equation.
  ! irr_e: the irregular source's term at time t (irregular_source_term; zero without one),
  ! computed once per time level by the caller (the corrector's iterations share it).
  pure subroutine full_rhs(m, h, s, src_shape, irr_e, damping, nu, wet, eta, u, t, e, f)
    type(model_t), intent(in) :: m
    real(dp), intent(in) :: irr_e(m%n)
    real(dp), intent(in) :: h(m%n), s(m%n), src_shape(m%n), damping(m%n), nu(m%n), eta(m%n), &
                            u(m%n), t
    integer, intent(in) :: wet(m%n)
    real(dp), intent(out) :: e(m%n), f(m%n)
    real(dp) :: d(m%n), nus(m%n), g1(m%n), g2(m%n)
    call boussinesq_rhs(m, h, s, wet, eta, u, e, f)
    if (m%src_omega > 0.0_dp) e = e + src_shape * source_ramp(t, m%src_ramp) * sin(m%src_omega * t)
    e = e + irr_e
    e = e - damping * eta
    f = f - damping * u
    d = h + eta
    call add_bottom_friction(m%n, m%cf, m%h_dry, d, u, f)
    if (m%wetdry .and. m%swash_visc > 0.0_dp) then
      ! Lax-Friedrichs-type viscosity swash_visc dx (|u| + sqrt(g D)) / 2 where
      ! the equations are non-dispersive (weight 1 - s: swash zone, troughs,
      ! breaking crests): their centred stencils have no dissipation of their own.
      nus = merge(0.5_dp * m%swash_visc * m%dx * (abs(u) + sqrt(m%g * max(d, 0.0_dp))) &
                  * (1.0_dp - s), 0.0_dp, wet == 1)
      if (any(nus > 0.0_dp)) then
        call ddx(m%n, m%dx, eta, m%even_l, m%even_r, g1)
        call ddx(m%n, m%dx, nus * g1, m%odd_l, m%odd_r, g2)
        e = e + g2
      end if
      nus = nus + nu
    else
      nus = nu
    end if
    if (any(nus > 0.0_dp)) call add_breaking_diffusion(m, d, u, nus, f)
    where (wet == 0)
      e = 0.0_dp
      f = 0.0_dp
    end where
  end subroutine full_rhs

  ! Largest change between corrector iterates (the paper: "absolute error of
  ! about 1e-5" in m for eta and m/s for u).
  pure real(dp) function iterate_change(n, new, old) result(r)
    integer, intent(in) :: n
    real(dp), intent(in) :: new(n), old(n)
    r = maxval(abs(new - old))
  end function iterate_change

  ! Step from t until t_stop. On failure the state is that of the last good step.
  subroutine advance_model(m, h, src_shape, irr, damping, eta, u, ehist, fhist, nhist, brk, &
                            t0brk, nu, wet, t, nstep, t_stop, iter_total, iter_max, &
                           ierr, errmsg)
    type(model_t), intent(in) :: m
    type(irregular_source_t), intent(in) :: irr
    real(dp), intent(in) :: h(m%n), src_shape(m%n), damping(m%n), t_stop
    real(dp), intent(inout) :: eta(m%n), u(m%n), ehist(m%n, 3), fhist(m%n, 3)
    real(dp), intent(inout) :: t0brk(m%n), nu(m%n), t
    integer, intent(inout) :: nhist, brk(m%n), wet(m%n), nstep, iter_total, iter_max
    integer, intent(out) :: ierr
    character(len=*), intent(out) :: errmsg
    real(dp) :: s(m%n), v0(m%n), eta1(m%n), u1(m%n), v1(m%n), eta2(m%n), u2(m%n)
    real(dp) :: e1(m%n), f1v(m%n), dt, err, eta_prev(m%n), u_prev(m%n), eta_mid(m%n)
    real(dp) :: ra(m%n), rb(m%n), rc(m%n), irr_e(m%n)
    ! cos and sin of omega_c t of the irregular source's components, rotated by omega_c dt
    ! each step (cw1, sw1: at t + dt); rot_c, rot_s: cos and sin of omega_c dt
    real(dp), allocatable :: cw(:), sw(:), cw1(:), sw1(:), rot_c(:), rot_s(:)
    integer :: it, k, n, mask(m%n)
    character(len=220) :: where_txt
    ierr = ERR_OK
    errmsg = ''
    n = m%n
    dt = m%dt
    if (dt <= 0.0_dp) then
      call set_error(ierr, errmsg, ERR_INPUT, 'time.dt must be > 0')
      return
    end if
    if (dt > 0.5_dp * m%dx / sqrt(m%g * max(maxval(h), 1.0e-12_dp))) then
      call set_error(ierr, errmsg, ERR_UNSTABLE, &
                     'time.dt exceeds the CFL limit 0.5 dx / sqrt(g h_max)')
      return
    end if
    if (m%wetdry) then
      call extrapolate_into_dry(m, h, wet, eta, u)
    end if
    call dispersion_mask(m, h, eta, wet, s)
    if (irr%first > 0) then
      cw = cos(irr%omega * t)
      sw = sin(irr%omega * t)
      rot_c = cos(irr%omega * dt)
      rot_s = sin(irr%omega * dt)
    else
      allocate (cw(0), sw(0), rot_c(0), rot_s(0))
    end if
    irr_e = 0.0_dp
    if (nhist < 1) then
      call irregular_source_term(irr, t, m%src_ramp, cw, sw, n, irr_e)
      call full_rhs(m, h, s, src_shape, irr_e, damping, nu, wet, eta, u, t, &
                    ehist(:, 1), fhist(:, 1))
      do k = 2, 3
        ehist(:, k) = ehist(:, 1)
        fhist(:, k) = fhist(:, 1)
      end do
      nhist = 3
    end if

    do while (t < t_stop - 0.5_dp * dt)
      ! predictor (26)-(27)
      eta1 = eta + dt / 12.0_dp * (23.0_dp * ehist(:, 1) - 16.0_dp * ehist(:, 2) &
                                   + 5.0_dp * ehist(:, 3))
      ! V^{n+1} - V^n must hold only the u_t terms of F1, so both levels use
      ! one eta, the mid-step value (eta frozen over the step)
      eta_mid = 0.5_dp * (eta + eta1)
      call v_operator(m, h, s, eta_mid, ra, rb, rc)
      call apply_v(n, ra, rb, rc, u, v0)
      v1 = v0 + dt / 12.0_dp * (23.0_dp * fhist(:, 1) - 16.0_dp * fhist(:, 2) &
                                + 5.0_dp * fhist(:, 3))
      call solve_v(m, ra, rb, rc, v1, u1)
      if (m%wetdry) call cap_froude(m, h, eta1, wet, u1)
      if (m%wetdry) call extrapolate_into_dry(m, h, wet, eta1, u1)
      ! corrector (28)-(29), iterated
      cw1 = cw * rot_c - sw * rot_s
      sw1 = sw * rot_c + cw * rot_s
      call irregular_source_term(irr, t + dt, m%src_ramp, cw1, sw1, n, irr_e)
      do it = 1, m%max_iter
        call full_rhs(m, h, s, src_shape, irr_e, damping, nu, wet, eta1, u1, t + dt, e1, f1v)
        eta2 = eta + dt / 24.0_dp * (9.0_dp * e1 + 19.0_dp * ehist(:, 1) &
                                     - 5.0_dp * ehist(:, 2) + ehist(:, 3))
        eta_mid = 0.5_dp * (eta + eta2)
        call v_operator(m, h, s, eta_mid, ra, rb, rc)
        call apply_v(n, ra, rb, rc, u, v0)
        v1 = v0 + dt / 24.0_dp * (9.0_dp * f1v + 19.0_dp * fhist(:, 1) &
                                  - 5.0_dp * fhist(:, 2) + fhist(:, 3))
        call solve_v(m, ra, rb, rc, v1, u2)
        if (m%wetdry) call cap_froude(m, h, eta2, wet, u2)
        if (m%wetdry) call extrapolate_into_dry(m, h, wet, eta2, u2)
        err = max(iterate_change(n, eta2, eta1), iterate_change(n, u2, u1))
        if (it == m%max_iter) then  ! kept only to locate a non-converging point
          eta_prev = eta1
          u_prev = u1
        end if
        eta1 = eta2
        u1 = u2
        if (err < m%tol) exit
      end do
      iter_total = iter_total + min(it, m%max_iter)
      iter_max = max(iter_max, min(it, m%max_iter))
      if (.not. (all(ieee_is_finite(eta1)) .and. all(ieee_is_finite(u1)))) then
        write (where_txt, '(a, i0, a, es12.5, a)') 'non-finite eta or u at step ', nstep + 1, &
          ', t = ', t + dt, ' s; state kept at the last good step'
        call set_error(ierr, errmsg, ERR_NAN, trim(where_txt))
        return
      end if
      if (err >= m%tol) then
        k = maxloc(abs(eta2 - eta_prev) + abs(u2 - u_prev), 1)
        write (where_txt, '(a, i0, a, es12.5, a, es9.2, a, i0, a, i0, a)') &
          'corrector did not converge at step ', nstep + 1, ', t = ', t + dt, &
          ' s (change ', err, ' after ', m%max_iter, ' iterations, largest at grid point ', k, &
          '); state kept at the last good step'
        call set_error(ierr, errmsg, ERR_NOT_CONVERGED, trim(where_txt))
        return
      end if
      ! accept the step
      eta = eta1
      u = u1
      t = t + dt
      cw = cw1
      sw = sw1
      nstep = nstep + 1
      if (m%wetdry) call update_wet_dry(m, h, eta, u, wet)
      ! the swash zone (s = 0) every step, with the 4th-order filter: there it is the
      ! dissipation of the non-dispersive equations; every filter_every steps the other
      ! wet cells with filter_order, against the 2 dx mode of the collocated grid
      mask = 0
      if (m%wetdry) mask = merge(1, 0, wet == 1 .and. s == 0.0_dp)
      if (any(mask == 1)) call filter_state(m, eta, u, mask, wet, 4)
      if (m%filter_every > 0) then
        if (mod(nstep, m%filter_every) == 0) then
          mask = merge(1, 0, wet == 1 .and. mask == 0)
          if (any(mask == 1)) call filter_state(m, eta, u, mask, wet, m%filter_order)
        end if
      end if
      call dispersion_mask(m, h, eta, wet, s)
      do k = 3, 2, -1
        ehist(:, k) = ehist(:, k - 1)
        fhist(:, k) = fhist(:, k - 1)
      end do
      ! breaking state from eta_t of the converged corrector, used through the next step
      if (m%breaking) call update_breaking(m, h, eta, e1, wet, t, brk, t0brk, nu)
      call full_rhs(m, h, s, src_shape, irr_e, damping, nu, wet, eta, u, t, &
                    ehist(:, 1), fhist(:, 1))
    end do
  end subroutine advance_model

  ! The Shapiro filter of one order on eta (even at walls) and u (odd) at the mask's cells.
  pure subroutine filter_state(m, eta, u, mask, wet, order)
    type(model_t), intent(in) :: m
    real(dp), intent(inout) :: eta(m%n), u(m%n)
    integer, intent(in) :: mask(m%n), wet(m%n), order
    call shapiro_filter(m%n, eta, merge(1, PARITY_ONE_SIDED, m%wall_l), &
                        merge(1, PARITY_ONE_SIDED, m%wall_r), mask, wet, order)
    call shapiro_filter(m%n, u, merge(-1, PARITY_ONE_SIDED, m%wall_l), &
                        merge(-1, PARITY_ONE_SIDED, m%wall_r), mask, wet, order)
  end subroutine filter_state

end module bous_abm
