! The particle interaction loop: continuity (B.1), momentum (B.2) with the symmetric
! pressure gradient (eq. 10) and Monaghan's (2000) tensile correction, Monaghan artificial
! viscosity (eqs. 14-16), laminar viscosity (Lo & Shao 2002 as SPHysics, or the Laplacian of
! eq. 11), SPS turbulence (sps.f90), repulsive wall forces (boundaries.f90), XSPH (eq. 13)
! and the Monaghan & Kos (1999) time-step limits.
! As SPHysics v2.2 (ac_2D), pairs of two boundary particles are never computed.
!
! Layout for speed: particles are gathered in cell order (structure of arrays,
! sorted_particles); each pair is visited once, along the half stencil of the cell list or
! from the Verlet list (neighbours.f90), and both partners are updated, into per-thread
! accumulators summed at the end, so the OpenMP loop needs neither atomics nor a second
! visit of the pair. The pair loop takes its settings as one record (interaction, as
! DualSPHysics' StInterParmsc).
! The SPS stress used in an evaluation is the one of the previous evaluation (its velocity
! gradient comes out of the same pair loop); the lag is one time step.
module sph_forces
  use pywrap_kinds, only: dp
  use sph_types, only: sph_settings, KIND_FLUID, KIND_REMOVED, BC_DYNAMIC, &
                       BC_REPULSIVE, SEARCH_ALL_PAIRS, uses_mdbc, uses_mdbc2
  use sph_mdbc, only: mdbc_densities, no_penetration_shift
  use sph_kernels, only: kernel_table, KERNEL_SUPPORT, table_lookup
  use sph_eos, only: tait_state
  use sph_neighbours, only: pair_search, update_pair_search, row_range, half_stencil_range
  use sph_sps, only: sps_stress, sps_width
  use sph_boundaries, only: repulsive_force, wall_spacing
  use sph_density_diffusion, only: diffusion_params, make_diffusion_params, &
                                   density_diffusion_rate, DD_NONE
  !$ use omp_lib, only: omp_get_max_threads, omp_get_thread_num
  implicit none
  private
  public :: rates, compute_rates, cell_size

  ! Particle data gathered in cell order (structure of arrays), sorted slot sa for the
  ! particle cl%order(sa): position, velocity, the velocity of the viscous terms (mDBC2: a
  ! wall's viscous velocity), density, 1/density, mass, the mass in the SPH sums (wm: every
  ! particle with dynamic boundaries, the fluid only with repulsive ones; 0 for an mDBC2 wall
  ! switched off), P/rho^2, sound speed, 1 for fluid (0: boundary), wall normal, a repulsive
  ! wall particle's spacing to its neighbours behind and ahead (SPHysics' deltaptb), the
  ! SPS stress/rho^2 of the previous evaluation, Monaghan's (2000) R_a, and the factor of the
  ! density diffusion a particle receives (0 for a boundary particle and for fluid its form
  ! leaves out).
  type sorted_particles
    real(dp), allocatable :: x(:), z(:), u(:), w(:), uv(:), wv(:), rho(:), ir(:), m(:), &
                             wm(:), p2(:), c(:), fl(:), nx(:), nz(:), db1(:), db2(:), &
                             txx(:), txz(:), tzz(:), tc(:), df(:)
  end type sorted_particles

  ! What the pair sums read besides the particles (as DualSPHysics' StInterParmsc).
  type interaction
    logical :: repulsive = .false., sps = .false., lo_shao = .false.
    logical :: viscous = .false.        ! a laminar term (nu > 0 or nu_wall > 0)
    real(dp) :: h = 0.0_dp, eta2 = 0.0_dp   ! eta^2 = 0.01 h^2 of eqs. 14-15
    real(dp) :: alpha = 0.0_dp, beta = 0.0_dp, nu = 0.0_dp, nu_wall = 0.0_dp
    real(dp) :: vbf = 1.0_dp            ! visco_bound: factor of fluid-wall viscous terms
    real(dp) :: c0 = 0.0_dp, g = 0.0_dp, h_swl = 0.0_dp   ! repulsive force
    ! 1 or 0: dynamic wall particles as XSPH partners (SPHysics celij_BC_Dalrymple), never
    ! repulsive ones
    real(dp) :: xwall = 0.0_dp
    type(diffusion_params) :: dd        ! density diffusion (density_diffusion.f90)
  end type interaction

  ! Time derivatives of one evaluation, in the caller's particle order, and the work arrays
  ! of the evaluation (kept between calls: fresh blocks every evaluation would be new,
  ! page-faulting memory every time).
  type rates
    real(dp), allocatable :: ax(:), az(:), drho(:), xu(:), xw(:)
    real(dp), allocatable :: txx(:), txz(:), tzz(:)   ! SPS stress / rho^2 for the next call
    ! 1 for a fluid particle that has crossed a repulsive wall: behind a wall particle (past
    ! its wall line, within half a wall spacing of its normal) and in front of none (a
    ! two-sided wall such as the paddle has particles facing both ways)
    integer, allocatable :: crossed(:)
    ! with mDBC: the velocity each wall particle shows in the viscous terms and 1, or 0 for
    ! a wall switched off (mdbc.f90's slip modes; the fluid entries are not used)
    real(dp), allocatable :: ub(:), wb(:), won(:)
    ! with mDBC2's no-penetration correction (s%no_penetration): the velocity correction
    ! of each fluid particle moving towards a first-layer wall particle, by component (0: none;
    ! mdbc.f90's no_penetration_shift)
    real(dp), allocatable :: npu(:), npw(:)
    real(dp) :: dt_cv = huge(1.0_dp)     ! min h / (c_a + max_b |mu_ab|)
    real(dp) :: fmax = 0.0_dp            ! max |dv/dt| of the fluid
    ! SPHysics' (variable_time_step_2D) limits: max_a c_a over the fluid, max over the pairs
    ! of h v_ab.r_ab/(r^2 + eta^2) (>= 0), |dv/dt| (with gravity) of the fluid particle
    ! whose acceleration without gravity is largest
    real(dp) :: cs_max = 0.0_dp, mu_max = 0.0_dp, fa_sph = 0.0_dp
    real(dp) :: power_bnd = 0.0_dp       ! power of the boundary forces on the fluid (W/m)
    type(pair_search) :: ps              ! cell list, Verlet list, thread shares
    type(sorted_particles) :: p
    real(dp), allocatable :: acc(:, :, :)   ! per-thread pair sums (quantity, slot, thread)
  end type rates

  ! accumulated quantities per particle
  integer, parameter :: QAX = 1, QAZ = 2, QDR = 3, QXU = 4, QXW = 5, QBX = 6, QBZ = 7, &
                        QUX = 8, QUZ = 9, QWX = 10, QWZ = 11, QCR = 12, QFR = 13, QMU = 14, &
                        NQ = 14   ! QMU, a maximum, last: the others are sums

contains

  ! Cell size: the kernel support (the repulsive force is cut there too).
  pure function cell_size(s) result(cs)
    type(sph_settings), intent(in) :: s
    real(dp) :: cs
    cs = KERNEL_SUPPORT * s%h
  end function cell_size

  ! With mDBC (wall_density = 'mdbc') the wall particles' densities in rho are first set
  ! from their ghost nodes (mdbc.f90), except at a corrector's evaluation (corrector
  ! present and true) unless s%mdbc_corrector; their density rate is their continuity's with
  ! mdbc_slip = vel0 and zero with the other slip modes (mdbc.f90).
  ! The SPS stress used in an evaluation is the one of the previous evaluation (its velocity
  ! gradient comes out of the same pair loop); the lag is one time step.
  ! wall_nb: each repulsive wall particle's neighbours along its line (boundaries.f90's
  ! wall_spacing; the Python side's Particles.wall_nb).
  subroutine compute_rates(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, wall_nb, s, tab, &
                           rt, corrector)
    integer, intent(in) :: n, kind(n), wall_nb(2, n)
    real(dp), intent(in) :: x(n), z(n), u(n), w(n), mass(n), nxb(n), nzb(n), dwall(n)
    real(dp), intent(inout) :: rho(n)
    type(sph_settings), intent(in) :: s
    type(kernel_table), intent(in) :: tab
    type(rates), intent(inout) :: rt
    logical, intent(in), optional :: corrector
    integer :: na, sa, i, nt, tid, it
    logical :: dynamic, mdbc, ghost_vel, wall_rate, correct
    real(dp) :: q(NQ), pbnd, dtcv, fmax, delta_sps, vmx, csx, ftens, fa, fam
    type(interaction) :: ip

    nt = 1
    !$ nt = omp_get_max_threads()
    call work_arrays(n, nt, rt)
    call update_pair_search(n, x, z, kind, s%xmin, s%xmax, s%zmin, s%zmax, cell_size(s), &
                            cell_size(s) + s%skin * s%h, 0.5_dp * s%skin * s%h, &
                            s%search == SEARCH_ALL_PAIRS, nt, rt%ps)
    na = rt%ps%cl%nact
    dynamic = s%boundary == BC_DYNAMIC
    mdbc = uses_mdbc(s)
    correct = mdbc
    if (mdbc .and. present(corrector)) correct = s%mdbc_corrector .or. .not. corrector
    if (correct) call mdbc_densities(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, s, &
                                     tab, rt%ps%cl, rt%ub, rt%wb, rt%won)
    ! the walls' viscous velocities and switches of the slip modes from their ghost nodes
    ! (the last correction)
    ghost_vel = uses_mdbc2(s)
    ! dynamic walls' density rate: their continuity (DBC; mDBC with vel0), else zero
    wall_rate = dynamic .and. .not. ghost_vel
    ip = make_interaction(s, mdbc)
    delta_sps = sps_width(s%dx)
    pbnd = 0.0_dp
    dtcv = huge(1.0_dp)
    fmax = 0.0_dp
    vmx = 0.0_dp
    csx = 0.0_dp
    ! tensile correction where the kernel has one (SPHysics: cubic, Gaussian)
    ftens = merge(1.0_dp, 0.0_dp, s%tensile .and. tab%inv_wref > 0.0_dp)

    ! one parallel region per evaluation: gather, pair sums, per-particle results
    !$omp parallel default(shared) private(tid, it, sa, i, q) &
    !$omp reduction(+:pbnd) reduction(min:dtcv) reduction(max:fmax, vmx, csx)
    tid = 1
    !$ tid = omp_get_thread_num() + 1
    associate(p => rt%p, cl => rt%ps%cl, ps => rt%ps)
    !$omp do schedule(static)
    do sa = 1, na
      i = cl%order(sa)
      p%x(sa) = x(i); p%z(sa) = z(i); p%u(sa) = u(i); p%w(sa) = w(i)
      p%uv(sa) = u(i); p%wv(sa) = w(i)
      if (ghost_vel .and. kind(i) /= KIND_FLUID) then
        p%uv(sa) = rt%ub(i); p%wv(sa) = rt%wb(i)
      end if
      p%rho(sa) = rho(i); p%m(sa) = mass(i); p%nx(sa) = nxb(i); p%nz(sa) = nzb(i)
      p%db1(sa) = 0.0_dp; p%db2(sa) = 0.0_dp
      if (ip%repulsive .and. kind(i) /= KIND_FLUID) &
        call wall_spacing(i, n, x, z, wall_nb(:, i), s%dx, p%db1(sa), p%db2(sa))
      p%ir(sa) = 1.0_dp / rho(i)
      p%fl(sa) = merge(1.0_dp, 0.0_dp, kind(i) == KIND_FLUID)
      p%wm(sa) = merge(1.0_dp, p%fl(sa), dynamic) * mass(i)
      ! mDBC2: a wall switched off carries no mass in the sums (DualSPHysics BMODE_MDBC2OFF)
      if (ghost_vel .and. kind(i) /= KIND_FLUID) p%wm(sa) = rt%won(i) * p%wm(sa)
      call tait_state(rho(i), s%rho0, s%b_tait, s%c0, s%gamma, p%p2(sa), p%c(sa))
      ! Monaghan (2000) R_a of SPHysics (celij_*): 0.01 P_a/rho_a^2 for P_a > 0, else
      ! 0.2 |P_a|/rho_a^2
      p%tc(sa) = ftens * merge(0.01_dp * p%p2(sa), 0.2_dp * abs(p%p2(sa)), p%p2(sa) > 0.0_dp)
      p%txx(sa) = rt%txx(i); p%txz(sa) = rt%txz(i); p%tzz(sa) = rt%tzz(i)
      p%df(sa) = p%fl(sa)
    end do
    !$omp end do nowait
    rt%acc(:, ps%lo(tid):ps%reach(tid), tid) = 0.0_dp
    !$omp barrier
    if (ip%dd%inner) then
      ! the inner-fluid forms of delta-SPH (DualSPHysics' DDT2, DDT1 with DBC): none for a
      ! fluid particle with a dynamic wall particle within its support
      !$omp do schedule(static)
      do sa = 1, na
        if (p%fl(sa) == 0.0_dp) cycle
        if (wall_within_support(ps, p, sa, tab%r2max)) p%df(sa) = 0.0_dp
      end do
      !$omp end do
    end if
    if (s%no_penetration) then
      !$omp do schedule(static)
      do sa = 1, na
        i = cl%order(sa)
        rt%npu(i) = 0.0_dp; rt%npw(i) = 0.0_dp
        if (p%fl(sa) /= 0.0_dp) call no_penetration_shift(n, x, z, u, w, kind, nxb, nzb, &
          dwall, s%dx, tab%r2max, cl, sa, rt%npu(i), rt%npw(i))
      end do
      !$omp end do
    end if
    ! static shares, about those of the gather above: each thread works mostly on the
    ! particles it gathered itself, in a slab of the flume (cells numbered z fastest);
    ! measured faster than dynamic blocks, whose data keeps moving between the cores' caches
    if (ps%hi(tid) >= ps%lo(tid)) &
      call pair_block(ps%lo(tid), ps%hi(tid), na, ps, p, ip, tab, rt%acc(:, 1:na, tid), vmx)
    !$omp barrier
    ! removed particles have no rates
    !$omp do schedule(static)
    do i = 1, n
      if (kind(i) /= KIND_REMOVED) cycle
      rt%ax(i) = 0.0_dp; rt%az(i) = 0.0_dp; rt%drho(i) = 0.0_dp
      rt%xu(i) = 0.0_dp; rt%xw(i) = 0.0_dp; rt%crossed(i) = 0
      rt%txx(i) = 0.0_dp; rt%txz(i) = 0.0_dp; rt%tzz(i) = 0.0_dp
      rt%npu(i) = 0.0_dp; rt%npw(i) = 0.0_dp
    end do
    !$omp end do nowait
    !$omp do schedule(static)
    do sa = 1, na
      q = 0.0_dp
      do it = 1, nt
        if (sa < ps%lo(it) .or. sa > ps%reach(it)) cycle
        q(1:NQ - 1) = q(1:NQ - 1) + rt%acc(1:NQ - 1, sa, it)
        q(QMU) = max(q(QMU), rt%acc(QMU, sa, it))
      end do
      i = cl%order(sa)
      rt%crossed(i) = merge(1, 0, q(QCR) > 0.5_dp .and. q(QFR) < 0.5_dp)
      ! repulsive walls carry no density; dynamic ones do (Crespo et al. 2007), by their
      ! continuity, between mDBC's corrections too (vel0), or only from their ghost nodes
      rt%drho(i) = merge(q(QDR), 0.0_dp, p%fl(sa) /= 0.0_dp .or. wall_rate)
      if (p%fl(sa) == 0.0_dp) then
        rt%ax(i) = 0.0_dp; rt%az(i) = 0.0_dp; rt%xu(i) = 0.0_dp; rt%xw(i) = 0.0_dp
        rt%txx(i) = 0.0_dp; rt%txz(i) = 0.0_dp; rt%tzz(i) = 0.0_dp
        cycle
      end if
      rt%ax(i) = q(QAX)
      rt%az(i) = q(QAZ) - s%g
      rt%xu(i) = s%eps_xsph * q(QXU)
      rt%xw(i) = s%eps_xsph * q(QXW)
      pbnd = pbnd + p%m(sa) * (q(QBX) * p%u(sa) + q(QBZ) * p%w(sa))
      fmax = max(fmax, sqrt(rt%ax(i)**2 + rt%az(i)**2))
      csx = max(csx, p%c(sa))
      dtcv = min(dtcv, s%h / (p%c(sa) + q(QMU)))
      if (s%sps) then
        call sps_stress(q(QUX), q(QUZ), q(QWX), q(QWZ), p%rho(sa), delta_sps, s%cs_sps, &
                        s%ci_sps, rt%txx(i), rt%txz(i), rt%tzz(i))
        rt%txx(i) = rt%txx(i) / p%rho(sa)**2
        rt%txz(i) = rt%txz(i) / p%rho(sa)**2
        rt%tzz(i) = rt%tzz(i) / p%rho(sa)**2
      else
        rt%txx(i) = 0.0_dp; rt%txz(i) = 0.0_dp; rt%tzz(i) = 0.0_dp
      end if
    end do
    !$omp end do
    end associate
    !$omp end parallel
    rt%power_bnd = pbnd
    rt%dt_cv = dtcv
    rt%fmax = fmax
    rt%cs_max = csx
    rt%mu_max = vmx
    ! the fluid particle with the largest acceleration without gravity (the last of equal
    ! ones, as SPHysics' .ge.), and its acceleration with gravity
    fam = -1.0_dp
    rt%fa_sph = s%g
    do i = 1, n
      if (kind(i) /= KIND_FLUID) cycle
      fa = sqrt(rt%ax(i)**2 + (rt%az(i) + s%g)**2)
      if (fa >= fam) then
        fam = fa
        rt%fa_sph = sqrt(rt%ax(i)**2 + rt%az(i)**2)
      end if
    end do
  end subroutine compute_rates

  ! The pair loop's settings (mdbc: the walls' densities from mDBC).
  function make_interaction(s, mdbc) result(ip)
    type(sph_settings), intent(in) :: s
    logical, intent(in) :: mdbc
    type(interaction) :: ip
    logical :: dynamic
    dynamic = s%boundary == BC_DYNAMIC
    ip%repulsive = s%boundary == BC_REPULSIVE
    ip%sps = s%sps
    ip%lo_shao = s%lo_shao
    ip%viscous = s%nu > 0.0_dp .or. s%nu_wall > 0.0_dp
    ip%h = s%h
    ip%eta2 = 0.01_dp * s%h * s%h
    ip%alpha = s%alpha_visc
    ip%beta = s%beta_visc
    ip%nu = s%nu
    ip%nu_wall = s%nu_wall
    ip%vbf = s%visco_bound
    ip%c0 = s%c0
    ip%g = s%g
    ip%h_swl = s%h_swl
    ip%xwall = merge(1.0_dp, 0.0_dp, dynamic)
    ip%dd = make_diffusion_params(s%dd_kind, s%dd_delta, s%h, s%c0, s%rho0, s%g, s%b_tait, &
                                  s%gamma, dynamic, mdbc)
  end function make_interaction

  ! (Re)allocate the work arrays of rt for n particles and nt threads; the SPS stress starts
  ! at zero.
  subroutine work_arrays(n, nt, rt)
    integer, intent(in) :: n, nt
    type(rates), intent(inout) :: rt
    if (allocated(rt%ax)) then
      if (size(rt%ax) == n .and. size(rt%acc, 3) == nt) return
      deallocate(rt%ub, rt%wb, rt%won, rt%npu, rt%npw)
      deallocate(rt%crossed, rt%ax, rt%az, rt%drho, rt%xu, rt%xw, rt%txx, rt%txz, rt%tzz, &
                 rt%acc)
      associate(p => rt%p)
      deallocate(p%x, p%z, p%u, p%w, p%uv, p%wv, p%rho, p%ir, p%m, p%wm, p%p2, p%c, p%fl, &
                 p%nx, p%nz, p%db1, p%db2, p%txx, p%txz, p%tzz, p%tc, p%df)
      end associate
    end if
    allocate(rt%ub(n), rt%wb(n), rt%won(n), rt%npu(n), rt%npw(n))
    rt%ub = 0.0_dp; rt%wb = 0.0_dp; rt%won = 1.0_dp; rt%npu = 0.0_dp; rt%npw = 0.0_dp
    allocate(rt%crossed(n), rt%ax(n), rt%az(n), rt%drho(n), rt%xu(n), rt%xw(n), rt%txx(n), &
             rt%txz(n), rt%tzz(n), rt%acc(NQ, n, nt))
    associate(p => rt%p)
    allocate(p%x(n), p%z(n), p%u(n), p%w(n), p%uv(n), p%wv(n), p%rho(n), p%ir(n), p%m(n), &
             p%wm(n), p%p2(n), p%c(n), p%fl(n), p%nx(n), p%nz(n), p%db1(n), p%db2(n), &
             p%txx(n), p%txz(n), p%tzz(n), p%tc(n), p%df(n))
    end associate
    rt%txx = 0.0_dp; rt%txz = 0.0_dp; rt%tzz = 0.0_dp
    rt%crossed = 0
  end subroutine work_arrays

  ! The pair sums of the sorted particles lo..hi with their partners: each particle first
  ! collects its partners within the support in two lists (candidates), fluid-fluid pairs
  ! and pairs with a wall particle, then sums each (fluid_pair_sums, wall_pair_sums). acc: this thread's sums.
  subroutine pair_block(lo, hi, na, ps, p, ip, tab, acc, vmax)
    integer, intent(in) :: lo, hi, na
    type(pair_search), intent(in) :: ps
    type(sorted_particles), intent(in) :: p
    type(interaction), intent(in) :: ip
    type(kernel_table), intent(in) :: tab
    real(dp), intent(inout) :: acc(NQ, na), vmax
    integer :: nb(ps%maxc), nw(ps%maxc)
    integer :: sa, m, mw
    real(dp) :: q(NQ)
    do sa = lo, hi
      call candidates(sa, ps, p, tab%r2max, nb, m, nw, mw)
      q = 0.0_dp
      call fluid_pair_sums(sa, m, nb, p, ip, tab, na, acc, q, vmax)
      call wall_pair_sums(sa, mw, nw, p, ip, tab, na, acc, q, vmax)
      acc(1:NQ - 1, sa) = acc(1:NQ - 1, sa) + q(1:NQ - 1)
      acc(QMU, sa) = max(acc(QMU, sa), q(QMU))
    end do
  end subroutine pair_block

  ! The partners of sorted slot sa within the kernel support, along the half stencil
  ! (later particles of its own cell and the cell above, then the three cells of the next
  ! column) or from the Verlet list: fluid-fluid pairs in nb(1:m), pairs with a wall
  ! particle in nw(1:mw); pairs of two boundary particles are left out (SPHysics ac_2D).
  ! A branch-free compaction: about 2 in 3 candidates are rejected, in no predictable
  ! pattern.
  subroutine candidates(sa, ps, p, r2max, nb, m, nw, mw)
    integer, intent(in) :: sa
    type(pair_search), intent(in) :: ps
    type(sorted_particles), intent(in) :: p
    real(dp), intent(in) :: r2max
    integer, intent(out) :: nb(ps%maxc), m, nw(ps%maxc), mw
    integer :: k, sb, s1, s2, near, ff
    real(dp) :: xa, za, fla, drx, drz, r2
    xa = p%x(sa); za = p%z(sa); fla = p%fl(sa)
    m = 0
    mw = 0
    if (ps%listed) then
      ! the Verlet list holds no pair of two boundary particles, its fluid-fluid pairs first
      call within_support(ps%vlist(ps%vstart(sa):ps%vsplit(sa) - 1), nb, m)
      call within_support(ps%vlist(ps%vsplit(sa):ps%vstart(sa + 1) - 1), nw, mw)
      return
    end if
    do k = 1, 2
      call half_stencil_range(ps%cl, sa, k, s1, s2)
      do sb = s1, s2
        drx = xa - p%x(sb)
        drz = za - p%z(sb)
        r2 = drx * drx + drz * drz
        near = merge(1, 0, r2 < r2max) * merge(1, 0, fla + p%fl(sb) > 0.5_dp)
        ff = merge(1, 0, fla + p%fl(sb) > 1.5_dp)
        nb(m + 1) = sb
        nw(mw + 1) = sb
        m = m + near * ff
        mw = mw + near * (1 - ff)
      end do
    end do
  contains
    ! The particles of list (sorted slots) within the support of sa, appended to
    ! out(1:cnt) by the same branch-free compaction.
    pure subroutine within_support(list, out, cnt)
      integer, intent(in) :: list(:)
      integer, intent(inout) :: out(:), cnt
      integer :: j, b
      real(dp) :: dx, dz
      do j = 1, size(list)
        b = list(j)
        dx = xa - p%x(b)
        dz = za - p%z(b)
        out(cnt + 1) = b
        cnt = cnt + merge(1, 0, dx * dx + dz * dz < r2max)
      end do
    end subroutine within_support
  end subroutine candidates

  ! The pair terms of sorted particle a (slot sa) with its partners list(1:m): continuity
  ! (B.1) with density diffusion, momentum (B.2, eq. 10) with the artificial viscosity
  ! (eqs. 14-16) and Monaghan's (2000) tensile term, laminar viscosity (Lo & Shao 2002 as
  ! SPHysics, or eq. 11), the SPS stress divergence, the repulsive wall force (Monaghan &
  ! Kos 1999), XSPH (eq. 13) and the velocity gradient of the SPS stress. The sums of a run
  ! on in q; each partner b's go to acc(:, b).
  ! The text is pair_sums.inc, compiled twice: wall_pair_sums (walls = .true.: every pair
  ! has one wall particle, the general form) and fluid_pair_sums (walls = .false.:
  ! fluid-fluid pairs, most pairs, where the wall factors are 1 and the wall terms drop).
  subroutine fluid_pair_sums(sa, m, list, p, ip, tab, na, acc, q, vmax)
    logical, parameter :: walls = .false.
    include 'pair_sums.inc'
  end subroutine fluid_pair_sums

  subroutine wall_pair_sums(sa, m, list, p, ip, tab, na, acc, q, vmax)
    logical, parameter :: walls = .true.
    include 'pair_sums.inc'
  end subroutine wall_pair_sums

  ! A wall particle (dynamic: only they are in the sorted arrays with fl = 0 here) within
  ! the kernel support of slot sa: the 3 x 3 cells around its cell (the cell list's, made
  ! with the Verlet skin, so the support stays inside them while the list is reused).
  logical function wall_within_support(ps, p, sa, r2max) result(near)
    type(pair_search), intent(in) :: ps
    type(sorted_particles), intent(in) :: p
    integer, intent(in) :: sa
    real(dp), intent(in) :: r2max
    integer :: d, s1, s2, sb
    near = .false.
    do d = -1, 1
      call row_range(ps%cl, ps%cl%cell(sa), d, s1, s2)
      do sb = s1, s2
        if (p%fl(sb) /= 0.0_dp) cycle
        if ((p%x(sa) - p%x(sb))**2 + (p%z(sa) - p%z(sb))**2 < r2max) then
          near = .true.
          return
        end if
      end do
    end do
  end function wall_within_support

end module sph_forces
