! Time integration from t to t_stop (Gomez-Gesteira et al. 2012, SPHysics):
! predictor-corrector (Monaghan 1989) and symplectic position Verlet (Leimkuhler et al. 1996),
! both with SPHysics' time step (the smaller of the limits at x^n and at the half step)
! with two evaluations per step as SPHysics v2.2, Verlet with an Euler step every N steps
! (Verlet 1967), Beeman (1976) predictor-corrector with two evaluations per step as
! SPHysics v2.2 (step_verlet_2D.f, step_beeman_2D.f); the variable step of Monaghan & Kos
! (1999), or a fixed one.
! Dynamic wall particles: density updated every dbc_every steps and floored at rho0 (SPHysics'
! ndt_DBCPerform and its Hughes & Graham 2009 correction), except with Verlet (as SPHysics).
! The state arrays belong to the caller (Python); what a step needs of the steps before it
! travels between calls with them: the next time step (dt_next) and, for Verlet and Beeman,
! hist, the previous step's velocity and density (Verlet's u^{n-1}, w^{n-1}, rho^{n-1}) or
! rates (Beeman's F^{n-1}: du/dt, dw/dt, drho/dt), valid when hist_ok >= 1 (Verlet: 2 when
! the last step was cut short to end on an output time).
module sph_integrators
  use pywrap_kinds, only: dp, ERR_OK, ERR_UNSTABLE, ERR_NAN, ERR_STATE, ERR_INPUT, set_error
  use sph_types, only: sph_settings, KIND_FLUID, KIND_REMOVED, INT_PC, INT_SYMPLECTIC, &
                       INT_VERLET, INT_BEEMAN, uses_mdbc2
  use sph_eos, only: tait_sound_speed
  use sph_kernels, only: kernel_table, build_kernel_table
  use sph_forces, only: rates, compute_rates
  use sph_wavemaker, only: paddle_motion
  use sph_boundaries, only: remove_escaped, remove_particle
  use sph_density_filter, only: density_filter
  use sph_wave_absorption, only: absorption_update, paddle_face_depth
  use sph_wavemaker, only: paddle_target, irregular_target_elevation
  implicit none
  private
  public :: advance_state, time_step_sphysics

contains

  ! SPHysics v2.2 variable_time_step_2D (Monaghan & Kos 1999): dt = CFL min(dt_f, dt_cv),
  ! dt_f = sqrt(h/|f|) of the fluid particle with the largest acceleration without gravity
  ! (fa: its acceleration with gravity), dt_cv = h/(max_a c_a + max_ab h v_ab.r_ab/(r^2 +
  ! eta^2)) (mu_max >= 0).
  pure function time_step_sphysics(s, fa, cs_max, mu_max) result(dt)
    type(sph_settings), intent(in) :: s
    real(dp), intent(in) :: fa, cs_max, mu_max
    real(dp) :: dt, dtf, dtc
    dtf = huge(1.0_dp)
    if (fa > 0.0_dp) dtf = sqrt(s%h / fa)
    dtc = dtf
    if (cs_max > 0.0_dp) dtc = s%h / (cs_max + mu_max)
    dt = s%cfl * min(dtf, dtc)
  end function time_step_sphysics

  subroutine advance_state(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, wall_nb, xr, zr, &
                           nxr, nzr, s_in, &
                           t, t_stop, dt_last, dt_next, step, max_steps, nremoved, work_bnd, &
                           absorb, hist, hist_ok, &
                           ierr, errmsg)
    integer, intent(in) :: n, max_steps
    real(dp), intent(inout) :: x(n), z(n), u(n), w(n), rho(n), nxb(n), nzb(n)
    real(dp), intent(in) :: mass(n), dwall(n), xr(n), zr(n), nxr(n), nzr(n), t_stop
    integer, intent(inout) :: kind(n), step, nremoved
    integer, intent(in) :: wall_nb(2, n)   ! repulsive walls' neighbours (forces.f90)
    type(sph_settings), intent(in) :: s_in
    real(dp), intent(inout) :: t, dt_last, work_bnd, absorb(5)   ! absorb: see api.f90
    ! symplectic, predictor-corrector, Beeman: the step after this call's last one
    ! (SPHysics: the smaller of the two limits of the last step); 0 before the first step
    real(dp), intent(inout) :: dt_next
    ! Verlet: u, w, rho of the step before; Beeman: its rates (module header)
    real(dp), intent(inout) :: hist(3, n)
    integer, intent(inout) :: hist_ok
    integer, intent(out) :: ierr
    character(len=*), intent(out) :: errmsg

    type(kernel_table) :: tab
    type(rates) :: rt
    real(dp), allocatable :: x0(:), z0(:), u0(:), w0(:), r0(:), xp(:), zp(:), up(:), wp(:), rp(:)
    real(dp), allocatable :: axm(:), azm(:), drm(:), ax0(:), az0(:), dr0(:)
    real(dp) :: dt, eps, dtp, mu1, csn
    integer :: nloc, i
    logical :: fluid, euler, fresh, walls, mdbc2, nopen, cut, restart
    type(sph_settings) :: s   ! s_in with the active-absorption state (wave_absorption.f90)

    ierr = ERR_OK
    errmsg = ''
    s = s_in
    call absorption_start()
    if (n < 1) then
      call set_error(ierr, errmsg, ERR_INPUT, 'advance: no particles')
      return
    end if
    call build_kernel_table(s%kernel, s%h, tab)
    ! mDBC2 (the slip modes): a wall keeps the density its ghost node set, neither
    ! integrated nor floored between corrections (DualSPHysics' ComputeVelrhoBound and
    ! symplectic steps for BMODE_MDBC2 and BMODE_MDBC2OFF)
    mdbc2 = uses_mdbc2(s)
    nopen = s%no_penetration
    if (nopen .and. (.not. mdbc2 .or. s%integrator == INT_BEEMAN)) then
      call set_error(ierr, errmsg, ERR_INPUT, 'advance: the no-penetration correction '// &
                     'needs mDBC2 (mdbc_slip no_slip or free_slip) and an integrator '// &
                     'other than beeman')
      return
    end if
    allocate(x0(n), z0(n), u0(n), w0(n), r0(n))
    if (s%integrator == INT_VERLET) then
      allocate(xp(n), zp(n), up(n), wp(n), rp(n))
      ! SPHysics' first step (getdata_2D.f: uo = up, rhoo = rhop): u^{-1} = u^0, so
      ! u^1 = u^0 + 2 dt F^0 unless it is an Euler step
      if (hist_ok >= 1) then
        up = hist(1, :); wp = hist(2, :); rp = hist(3, :)
      else
        up = u; wp = w; rp = rho
      end if
    end if
    if (s%integrator == INT_BEEMAN) then
      allocate(axm(n), azm(n), drm(n), ax0(n), az0(n), dr0(n))
      ! SPHysics' first step (getdata_2D.f: udotm1 = udoto = 0): F^{-1} = 0
      if (hist_ok >= 1) then
        axm = hist(1, :); azm = hist(2, :); drm = hist(3, :)
      else
        axm = 0.0_dp; azm = 0.0_dp; drm = 0.0_dp
      end if
    end if
    call paddle_motion(n, kind, xr, zr, nxr, nzr, s, t, x, z, u, w, nxb, nzb)
    call compute_rates(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, wall_nb, s, tab, rt)
    ! the SPS stress of an evaluation comes from the previous one: warm it up
    if (s%sps) call compute_rates(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, wall_nb, s, &
                                  tab, rt)
    nloc = 0
    fresh = .true.   ! rt holds the rates of the current state
    restart = hist_ok == 2   ! Verlet: the last step was cut short

    do while (t < t_stop - 1.0e-12_dp)
      if (nloc >= max_steps) then
        call set_error(ierr, errmsg, ERR_UNSTABLE, 'advance: more than max_steps steps in '// &
                       'one output interval; time step collapsed at t = '//num(t))
        return
      end if
      if (s%integrator == INT_VERLET) then
        ! SPHysics' step_verlet_2D: variable_time_step_2D of the rates at x^n
        dt = time_step_sphysics(s, rt%fa_sph, rt%cs_max, rt%mu_max)
        if (s%dt_fixed > 0.0_dp) dt = s%dt_fixed
      else
        ! SPHysics (symplectic, predictor-corrector, Beeman): rates at x^n first (the
        ! predictor-corrector has them from the end of the last step); their limit bounds
        ! the next step, this step is the one the last step set (dt_initial, or this limit,
        ! before the first)
        if (.not. fresh) &
          call compute_rates(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, wall_nb, s, tab, rt)
        mu1 = rt%mu_max
        dtp = time_step_sphysics(s, rt%fa_sph, rt%cs_max, mu1)
        dt = dt_next
        if (.not. (dt > 0.0_dp)) dt = merge(s%dt_initial, dtp, s%dt_initial > 0.0_dp)
        if (s%dt_fixed > 0.0_dp) dt = s%dt_fixed
      end if
      fresh = .false.
      ! dynamic wall particles take part in this step's density update (ndt_DBCPerform)
      walls = mod(step + 1, s%dbc_every) == 0 .and. .not. mdbc2
      if (.not. (dt > 1.0e-10_dp)) then
        call set_error(ierr, errmsg, ERR_UNSTABLE, 'time step '//num(dt)//' s at step '// &
                       inum(step)//', t = '//num(t))
        return
      end if
      ! the step is cut to end on the output time (SPHysics writes after the step that
      ! crosses it instead)
      cut = t_stop - t < dt * (1.0_dp - 1.0e-9_dp)
      dt = min(dt, t_stop - t)
      !$omp parallel do schedule(static)
      do i = 1, n
        x0(i) = x(i); z0(i) = z(i); u0(i) = u(i); w0(i) = w(i); r0(i) = rho(i)
      end do
      !$omp end parallel do

      select case (s%integrator)
      case (INT_PC)
        ! Monaghan (1989): predictor to t + dt/2, rates there, corrector, phi = 2 phi_half - phi0
        call half_step()
        ! the next step: the smaller of the limits at x^n and at the predicted half step
        ! (step_predictor_corrector_2D, the sound speed of the predicted densities)
        dt_next = min(dtp, time_step_sphysics(s, rt%fa_sph, rt%cs_max, max(mu1, rt%mu_max)))
        !$omp parallel do schedule(static)
        do i = 1, n
          if (kind(i) == KIND_REMOVED) cycle
          if (kind(i) /= KIND_FLUID) then
            ! SPHysics floors the corrected half step and the extrapolation
            if (walls) rho(i) = wall_rho(2.0_dp * wall_rho(r0(i) + 0.5_dp * dt * rt%drho(i)) &
                                         - r0(i))
            cycle
          end if
          rho(i) = r0(i) + dt * rt%drho(i)
          ! positions with the mid-step (predicted) velocity, then the velocity
          x(i) = x0(i) + dt * (u(i) + rt%xu(i))
          z(i) = z0(i) + dt * (w(i) + rt%xw(i))
          u(i) = u0(i) + dt * rt%ax(i)
          w(i) = w0(i) + dt * rt%az(i)
          if (nopen) call no_penetration(i)
        end do
        !$omp end parallel do
        call finish_step(.true.)
        if (ierr /= ERR_OK) return
        call compute_rates(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, wall_nb, s, tab, rt)

      case (INT_SYMPLECTIC)
        ! SPHysics v2.2 step_symplectic_2D: rates F^n at x^n (above), half step
        ! x = x^n + dt/2 (v^n + XSPH^n), v = v^n + dt/2 a^n, rho = rho^n + dt/2 drho^n; rates
        ! F^{n+1/2} there; v^{n+1} = v^n + dt a^{n+1/2}, x^{n+1} = x^n + dt (v^n + v^{n+1})/2,
        ! rho^{n+1} = rho^n (2 - e)/(2 + e), e = -(drho/rho)^{n+1/2} dt. The next step is
        ! the smaller of the limits of F^n and of F^{n+1/2} (with the sound speed of the new
        ! densities and the larger viscous rate of the two, SPHysics variable_time_step_2D)
        call half_step()
        call symplectic_full_step(csn)
        dt_next = min(dtp, time_step_sphysics(s, rt%fa_sph, csn, max(mu1, rt%mu_max)))
        call finish_step(.true.)
        if (ierr /= ERR_OK) return

      case (INT_VERLET)
        ! SPHysics v2.2 step_verlet_2D: phi^{n+1} = phi^{n-1} + 2 dt F^n, x^{n+1} = x^n +
        ! dt V^n + dt^2 F^n / 2 (V: velocity + XSPH); an Euler step (phi^{n+1} = phi^n +
        ! dt F^n) every verlet_every steps (ndt_VerletPerform); phi^{-1} = phi^0. Ours: a
        ! step cut to end on an output time is an Euler step, and so is the one after it
        ! (the leapfrog spans two equal steps: from a cut one it would start a step off)
        euler = mod(step + 1, max(s%verlet_every, 1)) == 0 .or. cut .or. restart
        !$omp parallel do schedule(static) private(fluid)
        do i = 1, n
          if (kind(i) == KIND_REMOVED) cycle
          fluid = kind(i) == KIND_FLUID
          if (euler) then
            rho(i) = r0(i) + dt * rt%drho(i)
            if (fluid) then
              u(i) = u0(i) + dt * rt%ax(i)
              w(i) = w0(i) + dt * rt%az(i)
            end if
          else
            rho(i) = rp(i) + 2.0_dp * dt * rt%drho(i)
            if (fluid) then
              u(i) = up(i) + 2.0_dp * dt * rt%ax(i)
              w(i) = wp(i) + 2.0_dp * dt * rt%az(i)
            end if
          end if
          if (fluid) then
            x(i) = x0(i) + dt * (u0(i) + rt%xu(i)) + 0.5_dp * dt * dt * rt%ax(i)
            z(i) = z0(i) + dt * (w0(i) + rt%xw(i)) + 0.5_dp * dt * dt * rt%az(i)
            if (nopen) call no_penetration(i)
          end if
        end do
        !$omp end parallel do
        xp = x0; zp = z0; up = u0; wp = w0; rp = r0
        hist(1, :) = up; hist(2, :) = wp; hist(3, :) = rp
        restart = cut
        hist_ok = merge(2, 1, cut)   ! 2: the next step (another call's first) is Euler
        call finish_step(.true.)
        if (ierr /= ERR_OK) return
        call compute_rates(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, wall_nb, s, tab, rt)

      case (INT_BEEMAN)
        ! SPHysics v2.2 step_beeman_2D (Beeman 1976), two evaluations a step: F^n at x^n
        ! (above); predictor x* = x^n + dt V^n + dt^2 (4F^n - F^{n-1})/6,
        ! phi* = phi^n + dt (3F^n - F^{n-1})/2 (V: velocity + XSPH); F* at the prediction;
        ! corrector phi^{n+1} = phi^n + dt (5F* + 8F^n - F^{n-1})/12 and the positions again,
        ! x^{n+1} = x^n + dt V* + dt^2 (F*/6 + F^n/3) (V* with the predicted velocity). The
        ! next step is the smaller of the limits of F^n and F*
        ax0 = rt%ax; az0 = rt%az; dr0 = rt%drho
        !$omp parallel do schedule(static)
        do i = 1, n
          if (kind(i) == KIND_REMOVED) cycle
          if (kind(i) /= KIND_FLUID) then
            if (walls) rho(i) = wall_rho(r0(i) + 0.5_dp * dt * (3.0_dp * dr0(i) - drm(i)))
            cycle
          end if
          rho(i) = r0(i) + 0.5_dp * dt * (3.0_dp * dr0(i) - drm(i))
          x(i) = x0(i) + dt * (u0(i) + rt%xu(i)) + dt * dt / 6.0_dp * (4.0_dp * ax0(i) - axm(i))
          z(i) = z0(i) + dt * (w0(i) + rt%xw(i)) + dt * dt / 6.0_dp * (4.0_dp * az0(i) - azm(i))
          u(i) = u0(i) + 0.5_dp * dt * (3.0_dp * ax0(i) - axm(i))
          w(i) = w0(i) + 0.5_dp * dt * (3.0_dp * az0(i) - azm(i))
        end do
        !$omp end parallel do
        call paddle_motion(n, kind, xr, zr, nxr, nzr, s, t + dt, x, z, u, w, nxb, nzb)
        call compute_rates(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, wall_nb, s, tab, rt, &
                           corrector=.true.)
        dt_next = min(dtp, time_step_sphysics(s, rt%fa_sph, rt%cs_max, max(mu1, rt%mu_max)))
        !$omp parallel do schedule(static)
        do i = 1, n
          if (kind(i) == KIND_REMOVED) cycle
          if (kind(i) /= KIND_FLUID) then
            if (walls) rho(i) = wall_rho(r0(i) + dt / 12.0_dp * (5.0_dp * rt%drho(i) + &
                                         8.0_dp * dr0(i) - drm(i)))
            cycle
          end if
          rho(i) = r0(i) + dt / 12.0_dp * (5.0_dp * rt%drho(i) + 8.0_dp * dr0(i) - drm(i))
          ! the positions first: V* holds the predicted velocity still in u, w
          x(i) = x0(i) + dt * (u(i) + rt%xu(i)) + dt * dt * (rt%ax(i) / 6.0_dp + ax0(i) / 3.0_dp)
          z(i) = z0(i) + dt * (w(i) + rt%xw(i)) + dt * dt * (rt%az(i) / 6.0_dp + az0(i) / 3.0_dp)
          u(i) = u0(i) + dt / 12.0_dp * (5.0_dp * rt%ax(i) + 8.0_dp * ax0(i) - axm(i))
          w(i) = w0(i) + dt / 12.0_dp * (5.0_dp * rt%az(i) + 8.0_dp * az0(i) - azm(i))
        end do
        !$omp end parallel do
        ! F^{n-1} of the next step; a dynamic wall's density rate is the one of its last
        ! density update (SPHysics sets the walls' rdoto on ndt_DBCPerform steps only)
        axm = ax0; azm = az0
        do i = 1, n
          if (kind(i) == KIND_FLUID .or. walls) drm(i) = dr0(i)
        end do
        hist(1, :) = axm; hist(2, :) = azm; hist(3, :) = drm
        hist_ok = 1
        call finish_step(.false.)   ! the paddle moved to t + dt before F*
        if (ierr /= ERR_OK) return

      case default
        call set_error(ierr, errmsg, ERR_INPUT, 'advance: unknown integrator code '// &
                       inum(s%integrator))
        return
      end select
    end do

  contains

    ! Half step of the predictor-corrector and the symplectic scheme: x^n + dt/2 (v^n +
    ! XSPH), v^n + dt/2 a, rho^n + dt/2 drho with the rates in rt, then the rates there.
    subroutine half_step()
      integer :: i
      !$omp parallel do schedule(static)
      do i = 1, n
        if (kind(i) == KIND_REMOVED) cycle
        if (kind(i) /= KIND_FLUID) then
          if (walls) rho(i) = wall_rho(r0(i) + 0.5_dp * dt * rt%drho(i))
          cycle
        end if
        rho(i) = r0(i) + 0.5_dp * dt * rt%drho(i)
        x(i) = x0(i) + 0.5_dp * dt * (u0(i) + rt%xu(i))
        z(i) = z0(i) + 0.5_dp * dt * (w0(i) + rt%xw(i))
        u(i) = u0(i) + 0.5_dp * dt * rt%ax(i)
        w(i) = w0(i) + 0.5_dp * dt * rt%az(i)
      end do
      !$omp end parallel do
      call paddle_motion(n, kind, xr, zr, nxr, nzr, s, t + 0.5_dp * dt, x, z, u, w, nxb, nzb)
      ! the corrector's evaluation of the two-stage schemes (mDBC's, DualSPHysics'
      ! INTERSTEP_SymCorrector)
      call compute_rates(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, wall_nb, s, tab, rt, &
                         corrector=.true.)
    end subroutine half_step

    ! Full step of the symplectic scheme from the mid-step rates: v^{n+1} = v^n + dt a,
    ! x^{n+1} = x^n + dt (v^n + v^{n+1})/2, rho^{n+1} = rho^n (2 - e)/(2 + e),
    ! e = -(drho/rho) dt; cmax: the largest sound speed of the new fluid densities.
    subroutine symplectic_full_step(cmax)
      real(dp), intent(out) :: cmax
      integer :: i
      real(dp) :: e
      cmax = 0.0_dp
      !$omp parallel do schedule(static) private(e) reduction(max:cmax)
      do i = 1, n
        if (kind(i) == KIND_REMOVED) cycle
        e = -rt%drho(i) / rho(i) * dt
        if (kind(i) /= KIND_FLUID) then
          if (walls) rho(i) = wall_rho(r0(i) * (2.0_dp - e) / (2.0_dp + e))
          cycle
        end if
        rho(i) = r0(i) * (2.0_dp - e) / (2.0_dp + e)
        cmax = max(cmax, tait_sound_speed(rho(i), s%rho0, s%c0, s%gamma))
        u(i) = u0(i) + dt * rt%ax(i)
        w(i) = w0(i) + dt * rt%az(i)
        x(i) = x0(i) + 0.5_dp * dt * (u0(i) + u(i))
        z(i) = z0(i) + 0.5_dp * dt * (w0(i) + w(i))
        if (nopen) call no_penetration(i)
      end do
      !$omp end parallel do
    end subroutine symplectic_full_step

    ! mDBC2's no-penetration correction (mdbc.f90's no_penetration_shift) at the end of
    ! the step of fluid particle i: in each corrected component the velocity is v^n plus
    ! the correction and the displacement dt times it (DualSPHysics' ComputeSymplecticCorr
    ! and ComputeVerletVarsFluid with MDBC2_NoPen; with the predictor-corrector, ours, the
    ! same at its final update).
    subroutine no_penetration(i)
      integer, intent(in) :: i
      if (rt%npu(i) /= 0.0_dp) then
        u(i) = u0(i) + rt%npu(i)
        x(i) = x0(i) + dt * u(i)
      end if
      if (rt%npw(i) /= 0.0_dp) then
        w(i) = w0(i) + rt%npw(i)
        z(i) = z0(i) + dt * w(i)
      end if
    end subroutine no_penetration

    ! Add the step's work on the boundary, move the paddle to t + dt (move_paddle: where the
    ! integrator has not yet), advance the clock, remove escaped particles, check the state,
    ! filter the density.
    subroutine finish_step(move_paddle)
      logical, intent(in) :: move_paddle
      integer :: j
      work_bnd = work_bnd + dt * rt%power_bnd
      if (move_paddle) &
        call paddle_motion(n, kind, xr, zr, nxr, nzr, s, t + dt, x, z, u, w, nxb, nzb)
      t = t + dt
      dt_last = dt
      step = step + 1
      nloc = nloc + 1
      ! particles that left the domain or crossed a wall go first: their state is no
      ! longer the fluid's
      call remove_escaped(n, x, z, u, w, kind, rt%crossed, s%xmin, s%xmax, s%zmin, s%zmax, &
                          nremoved)
      do j = 1, n
        if (kind(j) == KIND_REMOVED) cycle
        if (.not. (abs(rho(j)) < huge(1.0_dp) .and. abs(x(j)) < huge(1.0_dp) .and. &
                   abs(z(j)) < huge(1.0_dp) .and. abs(u(j)) < huge(1.0_dp) .and. &
                   abs(w(j)) < huge(1.0_dp))) then
          call set_error(ierr, errmsg, ERR_NAN, 'non-finite state of particle '//inum(j)// &
                         ' at step '//inum(step)//', t = '//num(t)//' s')
          return
        end if
        if (abs(rho(j) / s%rho0 - 1.0_dp) > s%rho_band) then
          if (s%rho_out) then
            ! DualSPHysics' RhopOut: the fluid particle leaves the run, the walls are free
            if (kind(j) == KIND_FLUID) call remove_particle(j, kind, u, w, nremoved)
            cycle
          end if
          call set_error(ierr, errmsg, ERR_STATE, 'density of particle '//inum(j)//' = '// &
                         num(rho(j))//' kg/m3 outside rho0*(1 +- '//num(s%rho_band)// &
                         ') at step '//inum(step)//', t = '//num(t)//' s')
          return
        end if
      end do
      if (s%filter_every > 0) then
        if (mod(step, s%filter_every) == 0) call density_filter(n, x, z, rho, mass, kind, s, tab)
      end if
      call absorption_step()
    end subroutine finish_step

    ! Density of a dynamic wall particle after an update: floored at rho0 as SPHysics'
    ! step routines (Hughes & Graham 2009), unless dbc_floor is off (mDBC2's walls are not
    ! updated: walls is false).
    pure function wall_rho(r) result(v)
      real(dp), intent(in) :: r
      real(dp) :: v
      v = r
      if (s%dbc_floor) v = max(r, s%rho0)
    end function wall_rho

    ! The absorption state from absorb (d_0 of the state at the first call).
    subroutine absorption_start()
      real(dp) :: xs, us
      if (.not. s%wm_absorb) return
      if (absorb(5) < 0.0_dp) then
        call paddle_target(s, t, xs, us)
        absorb(5) = paddle_face_depth(n, x, z, mass, kind, s, xs)
        absorb(3) = t
      end if
      s%wm_xc = absorb(1); s%wm_uc = absorb(2); s%wm_tc = absorb(3); s%wm_mean = absorb(4)
      s%wm_depth0 = absorb(5)
    end subroutine absorption_start

    ! Schaffer & Klopman (2000) correction from the state at the end of the step.
    subroutine absorption_step()
      real(dp) :: xs, us, xs_lag, us_lag
      if (.not. s%wm_absorb) return
      call paddle_target(s, t, xs, us)
      ! the target wave at the window's centre left the paddle x_m/c earlier (none before t = 0)
      us_lag = 0.0_dp
      if (s%wm_ncomp > 0) then   ! the irregular target wave at x_m, as a lagged velocity
        us_lag = s%wm_absorb_gain * irregular_target_elevation(s, t, &
                 s%wm_absorb_offset + 0.5_dp * s%wm_absorb_window)
      else if (t >= s%wm_absorb_lag) then
        call paddle_target(s, t - s%wm_absorb_lag, xs_lag, us_lag)
      end if
      call absorption_update(n, x, z, mass, kind, t, dt, xs, us_lag, s)
      absorb(1:4) = [s%wm_xc, s%wm_uc, s%wm_tc, s%wm_mean]
    end subroutine absorption_step

  end subroutine advance_state

  function num(v) result(txt)
    real(dp), intent(in) :: v
    character(len=:), allocatable :: txt
    character(len=32) :: buf
    write(buf, '(g0.6)') v
    txt = trim(adjustl(buf))
  end function num

  function inum(k) result(txt)
    integer, intent(in) :: k
    character(len=:), allocatable :: txt
    character(len=16) :: buf
    write(buf, '(i0)') k
    txt = trim(buf)
  end function inum

end module sph_integrators
