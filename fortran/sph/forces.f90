! The particle interaction loop: continuity (B.1), momentum (B.2) with the symmetric
! pressure gradient (eq. 10) and Monaghan's (2000) tensile correction, Monaghan artificial
! viscosity (eqs. 14-16), laminar viscosity (Lo & Shao 2002 as SPHysics, or the Laplacian of
! eq. 11), SPS turbulence (sps.f90), repulsive wall forces (boundaries.f90), XSPH (eq. 13)
! and the Monaghan & Kos (1999) time-step limits.
! As SPHysics v2.2 (ac_2D), pairs of two boundary particles are never computed.
!
! Layout for speed: particles are gathered in cell order (structure of arrays); each pair is
! visited once (own cell upward + the cell above + the three cells of the next column) and
! both partners are updated, into per-thread accumulators summed at the end, so the OpenMP
! loop needs neither atomics nor a second visit of the pair.
! With a skin (s%skin > 0) the candidates of each particle come from a Verlet list: the
! pairs of the half stencil within (support + skin) h, with the sorted order they were
! found in, kept over the following evaluations (both stages of a step and the steps after)
! until a particle has moved more than skin h / 2 since the list was made or one was
! removed. The pairs within the support are then the same set as a fresh search finds; only
! the order of the sums differs (round-off).
! The SPS stress used in an evaluation is the one of the previous evaluation (its velocity
! gradient comes out of the same pair loop); the lag is one time step.
module sph_forces
  use pywrap_kinds, only: dp
  use sph_types, only: sph_settings, KIND_FLUID, KIND_REMOVED, BC_DYNAMIC, &
                       BC_REPULSIVE, SEARCH_ALL_PAIRS, uses_mdbc, uses_mdbc2
  use sph_mdbc, only: mdbc_densities
  use sph_kernels, only: kernel_table, kernel_support
  use sph_eos, only: tait_state
  use sph_neighbours, only: cell_list, build_cell_list, row_range
  use sph_sps, only: sps_stress, sps_width
  use sph_boundaries, only: repulsive_force
  use sph_density_diffusion, only: diffusion_params, make_diffusion_params, &
                                   density_diffusion_rate, DD_NONE
  !$ use omp_lib, only: omp_get_max_threads, omp_get_thread_num
  implicit none
  private
  public :: rates, compute_rates, cell_size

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
    ! no_penetration_shift)
    real(dp), allocatable :: npu(:), npw(:)
    real(dp) :: dt_cv = huge(1.0_dp)     ! min h / (c_a + max_b |mu_ab|)
    real(dp) :: fmax = 0.0_dp            ! max |dv/dt| of the fluid
    ! SPHysics' (variable_time_step_2D) limits: max_a c_a over the fluid, max over the pairs
    ! of h v_ab.r_ab/(r^2 + eta^2) (>= 0), |dv/dt| (with gravity) of the fluid particle
    ! whose acceleration without gravity is largest
    real(dp) :: cs_max = 0.0_dp, mu_max = 0.0_dp, fa_sph = 0.0_dp
    real(dp) :: power_bnd = 0.0_dp       ! power of the boundary forces on the fluid (W/m)
    type(cell_list) :: cl
    ! particle data gathered in cell order (structure of arrays)
    real(dp), allocatable :: xs(:), zs(:), us(:), ws(:), rs(:), ms(:), pr2(:), cs(:), &
                             fl(:), wm(:), nxs(:), nzs(:), sxx(:), sxz(:), szz(:), ir(:), &
                             kp(:), tc(:), uvs(:), wvs(:)
    ! density diffusion's factor per slot: 0 for a fluid particle that its form leaves out
    ! (the inner-fluid forms: a dynamic wall particle within its support), else 1
    real(dp), allocatable :: df(:)
    real(dp), allocatable :: acc(:, :, :)   ! per-thread pair sums (quantity, slot, thread)
    ! Verlet list: partners of sorted slot sa in vlist(vstart(sa):vstart(sa + 1) - 1);
    ! positions and kinds when it was made; thread shares (slots lo..hi, partners up to reach)
    ! fluid-fluid partners first, those with a wall particle from vsplit(sa) on
    integer, allocatable :: vstart(:), vsplit(:), vlist(:), kb(:), lo(:), hi(:), reach(:)
    real(dp), allocatable :: xb(:), zb(:)
    integer :: maxc = 0
    logical :: listed = .false.
    integer :: builds = 0                ! lists made (diagnostic)
  end type rates

  ! accumulated quantities per particle
  integer, parameter :: QAX = 1, QAZ = 2, QDR = 3, QXU = 4, QXW = 5, QBX = 6, QBZ = 7, &
                        QUX = 8, QUZ = 9, QWX = 10, QWZ = 11, QCR = 12, QFR = 13, QMU = 14, &
                        NQ = 14   ! QMU, a maximum, last: the others are sums
  ! thread shares are whole blocks of sorted particles
  integer, parameter :: BLOCK = 64

contains

  ! Cell size: the kernel support (the repulsive force is cut there too).
  pure function cell_size(s) result(cs)
    type(sph_settings), intent(in) :: s
    real(dp) :: cs
    cs = kernel_support(s%kernel) * s%h
  end function cell_size

  ! With mDBC (wall_density = 'mdbc') the wall particles' densities in rho are first set
  ! from their ghost nodes (mdbc.f90), except at a corrector's evaluation (corrector
  ! present and true) unless s%mdbc_corrector; their density rate is their continuity's with
  ! mdbc_slip = vel0 and zero with the other slip modes (mdbc.f90).
  subroutine compute_rates(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, s, tab, rt, &
                           corrector)
    integer, intent(in) :: n, kind(n)
    real(dp), intent(in) :: x(n), z(n), u(n), w(n), mass(n), nxb(n), nzb(n), dwall(n)
    real(dp), intent(inout) :: rho(n)
    type(sph_settings), intent(in) :: s
    type(kernel_table), intent(in) :: tab
    type(rates), intent(inout) :: rt
    logical, intent(in), optional :: corrector
    integer :: na, sa, i, nt, tid, stride, it
    logical :: repulsive, dynamic, sps, viscous, use_list, mdbc, ghost_vel, wall_rate, &
               correct
    real(dp) :: q(NQ), eta2, pbnd, dtcv, fmax, h, delta_sps, vmx, csx, xwall, cwall, ftens, fa, &
                fam
    type(diffusion_params) :: ddp


    nt = 1
    !$ nt = omp_get_max_threads()
    call work_arrays(n, nt, rt)
    use_list = s%skin > 0.0_dp
    if (use_list) then
      if (rt%listed) rt%listed = list_valid(n, x, z, kind, 0.5_dp * s%skin * s%h, rt)
      if (.not. rt%listed) call build_verlet_list(n, x, z, kind, s, rt)
    else
      call build_cell_list(n, x, z, kind, s%xmin, s%xmax, s%zmin, s%zmax, cell_size(s), &
                           s%search == SEARCH_ALL_PAIRS, rt%cl)
      call stencil_shares(nt, rt)
    end if
    na = rt%cl%nact
    repulsive = s%boundary == BC_REPULSIVE
    dynamic = s%boundary == BC_DYNAMIC
    mdbc = uses_mdbc(s)
    correct = mdbc
    if (mdbc .and. present(corrector)) correct = s%mdbc_corrector .or. .not. corrector
    if (correct) call mdbc_densities(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, s, &
                                     tab, rt%cl, rt%ub, rt%wb, rt%won)
    ! the walls' viscous velocities and switches of the slip modes from their ghost nodes
    ! (the last correction)
    ghost_vel = uses_mdbc2(s)
    ! dynamic walls' density rate: their continuity (DBC; mDBC with vel0), else zero
    wall_rate = dynamic .and. .not. ghost_vel
    sps = s%sps
    viscous = s%nu > 0.0_dp .or. s%nu_wall > 0.0_dp
    h = s%h
    eta2 = 0.01_dp * h * h
    delta_sps = sps_width(s%dx)
    ddp = make_diffusion_params(s%dd_kind, s%dd_delta, h, s%c0, s%rho0, s%g, s%b_tait, &
                                s%gamma, dynamic, mdbc)
    stride = rt%cl%stride
    pbnd = 0.0_dp
    dtcv = huge(1.0_dp)
    fmax = 0.0_dp
    vmx = 0.0_dp
    csx = 0.0_dp
    ! XSPH partners: dynamic wall particles too (SPHysics celij_BC_Dalrymple), unless
    ! xsph_walls is off; never repulsive ones
    xwall = merge(1.0_dp, 0.0_dp, dynamic .and. s%xsph_walls)
    ! fluid's continuity partners: dynamic wall particles too (SPHysics), unless
    ! continuity_walls is off (repulsive ones carry no mass there anyway)
    cwall = merge(1.0_dp, 0.0_dp, s%continuity_walls)
    ! tensile correction where the kernel has one (SPHysics: cubic, Gaussian)
    ftens = merge(1.0_dp, 0.0_dp, s%tensile .and. tab%inv_wref > 0.0_dp)

    ! one parallel region per evaluation: gather, pair sums, per-particle results
    !$omp parallel default(shared) private(tid, it, sa, i, q) &
    !$omp reduction(+:pbnd) reduction(min:dtcv) reduction(max:fmax, vmx, csx)
    tid = 1
    !$ tid = omp_get_thread_num() + 1
    !$omp do schedule(static)
    do sa = 1, na
      i = rt%cl%order(sa)
      rt%xs(sa) = x(i); rt%zs(sa) = z(i); rt%us(sa) = u(i); rt%ws(sa) = w(i)
      rt%uvs(sa) = u(i); rt%wvs(sa) = w(i)
      if (ghost_vel .and. kind(i) /= KIND_FLUID) then
        rt%uvs(sa) = rt%ub(i); rt%wvs(sa) = rt%wb(i)
      end if
      rt%rs(sa) = rho(i); rt%ms(sa) = mass(i); rt%nxs(sa) = nxb(i); rt%nzs(sa) = nzb(i)
      rt%ir(sa) = 1.0_dp / rho(i)
      rt%fl(sa) = merge(1.0_dp, 0.0_dp, kind(i) == KIND_FLUID)
      ! pairs with kp_a + kp_b = 0, two boundary particles, are skipped (SPHysics ac_2D)
      rt%kp(sa) = rt%fl(sa)
      ! mass of particle b in the SPH sums: every particle with dynamic boundaries,
      ! fluid only with repulsive ones
      rt%wm(sa) = merge(1.0_dp, rt%fl(sa), dynamic) * mass(i)
      ! mDBC2: a wall switched off carries no mass in the sums (DualSPHysics BMODE_MDBC2OFF)
      if (ghost_vel .and. kind(i) /= KIND_FLUID) rt%wm(sa) = rt%won(i) * rt%wm(sa)
      call tait_state(rho(i), s%rho0, s%b_tait, s%c0, s%gamma, rt%pr2(sa), rt%cs(sa))
      ! Monaghan (2000) R_a of SPHysics (celij_*): 0.01 P_a/rho_a^2 for P_a > 0, else
      ! 0.2 |P_a|/rho_a^2
      rt%tc(sa) = ftens * merge(0.01_dp * rt%pr2(sa), 0.2_dp * abs(rt%pr2(sa)), &
                                rt%pr2(sa) > 0.0_dp)
      rt%sxx(sa) = rt%txx(i); rt%sxz(sa) = rt%txz(i); rt%szz(sa) = rt%tzz(i)
      rt%df(sa) = 1.0_dp
    end do
    !$omp end do nowait
    rt%acc(:, rt%lo(tid):rt%reach(tid), tid) = 0.0_dp
    !$omp barrier
    if (ddp%inner) then
      ! the inner-fluid forms of delta-SPH (DualSPHysics' DDT2, DDT1 with DBC): none for a
      ! fluid particle with a dynamic wall particle within its support
      !$omp do schedule(static)
      do sa = 1, na
        if (rt%fl(sa) == 0.0_dp) cycle
        if (wall_within_support(rt, sa, tab%r2max)) rt%df(sa) = 0.0_dp
      end do
      !$omp end do
    end if
    if (s%no_penetration) then
      !$omp do schedule(static)
      do sa = 1, na
        i = rt%cl%order(sa)
        rt%npu(i) = 0.0_dp; rt%npw(i) = 0.0_dp
        if (rt%fl(sa) /= 0.0_dp) call no_penetration_shift(rt, sa, n, dwall, s%dx, &
                                                           tab%r2max, rt%npu(i), rt%npw(i))
      end do
      !$omp end do
    end if
    ! static shares, about those of the gather above: each thread works mostly on the
    ! particles it gathered itself, in a slab of the flume (cells numbered z fastest);
    ! measured faster than dynamic blocks, whose data keeps moving between the cores' caches
    if (rt%hi(tid) >= rt%lo(tid)) &
      call pair_block(rt%lo(tid), rt%hi(tid), na, size(rt%cl%start), rt%cl%start, rt%cl%cell, &
                      stride, use_list, size(rt%vlist), rt%vstart, rt%vsplit, rt%vlist, rt%xs, rt%zs, rt%us, rt%ws, rt%uvs, rt%wvs, rt%rs, rt%ms, rt%wm, rt%ir, &
                      rt%pr2, rt%cs, rt%fl, rt%kp, rt%nxs, rt%nzs, rt%sxx, rt%sxz, rt%szz, &
                      rt%tc, repulsive, sps, viscous, s%lo_shao, h, s%alpha_visc, &
                      s%beta_visc, eta2, s%nu, s%nu_wall, s%visco_bound, s%dx, s%c0, s%g, &
                      s%h_swl, xwall, cwall, tab, rt%maxc, rt%acc(:, 1:na, tid), vmx, ddp, &
                      rt%df)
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
        if (sa < rt%lo(it) .or. sa > rt%reach(it)) cycle
        q(1:NQ - 1) = q(1:NQ - 1) + rt%acc(1:NQ - 1, sa, it)
        q(QMU) = max(q(QMU), rt%acc(QMU, sa, it))
      end do
      i = rt%cl%order(sa)
      rt%crossed(i) = merge(1, 0, q(QCR) > 0.5_dp .and. q(QFR) < 0.5_dp)
      ! repulsive walls carry no density; dynamic ones do (Crespo et al. 2007), by their
      ! continuity, between mDBC's corrections too (vel0), or only from their ghost nodes
      rt%drho(i) = merge(q(QDR), 0.0_dp, rt%fl(sa) /= 0.0_dp .or. wall_rate)
      if (rt%fl(sa) == 0.0_dp) then
        rt%ax(i) = 0.0_dp; rt%az(i) = 0.0_dp; rt%xu(i) = 0.0_dp; rt%xw(i) = 0.0_dp
        rt%txx(i) = 0.0_dp; rt%txz(i) = 0.0_dp; rt%tzz(i) = 0.0_dp
        cycle
      end if
      rt%ax(i) = q(QAX)
      rt%az(i) = q(QAZ) - s%g
      rt%xu(i) = s%eps_xsph * q(QXU)
      rt%xw(i) = s%eps_xsph * q(QXW)
      pbnd = pbnd + rt%ms(sa) * (q(QBX) * rt%us(sa) + q(QBZ) * rt%ws(sa))
      fmax = max(fmax, sqrt(rt%ax(i)**2 + rt%az(i)**2))
      csx = max(csx, rt%cs(sa))
      dtcv = min(dtcv, h / (rt%cs(sa) + q(QMU)))
      if (sps) then
        call sps_stress(q(QUX), q(QUZ), q(QWX), q(QWZ), rt%rs(sa), delta_sps, s%cs_sps, &
                        s%ci_sps, rt%txx(i), rt%txz(i), rt%tzz(i))
        rt%txx(i) = rt%txx(i) / rt%rs(sa)**2
        rt%txz(i) = rt%txz(i) / rt%rs(sa)**2
        rt%tzz(i) = rt%tzz(i) / rt%rs(sa)**2
      else
        rt%txx(i) = 0.0_dp; rt%txz(i) = 0.0_dp; rt%tzz(i) = 0.0_dp
      end if
    end do
    !$omp end do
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

  ! (Re)allocate the work arrays of rt for n particles and nt threads; the SPS stress starts
  ! at zero.
  subroutine work_arrays(n, nt, rt)
    integer, intent(in) :: n, nt
    type(rates), intent(inout) :: rt
    if (allocated(rt%ax)) then
      if (size(rt%ax) == n .and. size(rt%acc, 3) == nt) return
      deallocate(rt%vstart, rt%vsplit, rt%vlist, rt%kb, rt%lo, rt%hi, rt%reach, rt%xb, rt%zb)
      deallocate(rt%ub, rt%wb, rt%won, rt%uvs, rt%wvs, rt%npu, rt%npw)
      deallocate(rt%crossed, rt%ax, rt%az, rt%drho, rt%xu, rt%xw, rt%txx, rt%txz, rt%tzz, &
                 rt%xs, rt%zs, rt%us, rt%ws, rt%rs, rt%ms, rt%pr2, rt%cs, rt%fl, rt%wm, &
                 rt%nxs, rt%nzs, rt%sxx, rt%sxz, rt%szz, rt%ir, rt%kp, rt%tc, rt%df, rt%acc)
    end if
    allocate(rt%ub(n), rt%wb(n), rt%won(n), rt%uvs(n), rt%wvs(n), rt%npu(n), rt%npw(n))
    rt%ub = 0.0_dp; rt%wb = 0.0_dp; rt%won = 1.0_dp; rt%npu = 0.0_dp; rt%npw = 0.0_dp
    allocate(rt%crossed(n), rt%ax(n), rt%az(n), rt%drho(n), rt%xu(n), rt%xw(n), rt%txx(n), &
             rt%txz(n), rt%tzz(n), rt%xs(n), rt%zs(n), rt%us(n), rt%ws(n), rt%rs(n), rt%ms(n), &
             rt%pr2(n), rt%cs(n), rt%fl(n), rt%wm(n), rt%nxs(n), rt%nzs(n), rt%sxx(n), &
             rt%sxz(n), rt%szz(n), rt%ir(n), rt%kp(n), rt%tc(n), rt%df(n), rt%acc(NQ, n, nt))
    allocate(rt%vstart(n + 1), rt%vsplit(n), rt%vlist(max(1, 16 * n)), rt%kb(n), rt%lo(nt), rt%hi(nt), &
             rt%reach(nt), rt%xb(n), rt%zb(n))
    rt%txx = 0.0_dp; rt%txz = 0.0_dp; rt%tzz = 0.0_dp
    rt%crossed = 0
    rt%listed = .false.
  end subroutine work_arrays

  ! Thread shares of the cell-stencil search: static shares of whole blocks; thread t sums
  ! the pairs of slots lo(t)..hi(t) and touches partner slots up to reach(t) (the half
  ! stencil only looks forward), so its accumulator is zeroed and summed on lo(t)..reach(t)
  ! only. Also the longest candidate list of one particle (own cell and the one above,
  ! three cells of the next column).
  subroutine stencil_shares(nt, rt)
    integer, intent(in) :: nt
    type(rates), intent(inout) :: rt
    integer :: it, nblock, na, stride, c
    na = rt%cl%nact
    stride = rt%cl%stride
    rt%maxc = 1
    do c = stride + 1, stride * (rt%cl%ncx + 1) - 2
      rt%maxc = max(rt%maxc, rt%cl%start(c + 2) - rt%cl%start(c) + &
                    rt%cl%start(c + stride + 2) - rt%cl%start(c + stride - 1))
    end do
    nblock = (na + BLOCK - 1) / BLOCK
    do it = 1, nt
      rt%lo(it) = ((it - 1) * nblock / nt) * BLOCK + 1
      rt%hi(it) = min((it * nblock / nt) * BLOCK, na)
      rt%reach(it) = rt%hi(it)
      if (rt%hi(it) >= rt%lo(it)) rt%reach(it) = min(na, max(rt%hi(it), &
        rt%cl%start(rt%cl%cell(rt%hi(it)) + stride + 2) - 1))
    end do
  end subroutine stencil_shares

  ! Whether the Verlet list of rt still holds every pair within the support: no particle
  ! has moved more than half the skin (dmax) since it was made and none was removed.
  function list_valid(n, x, z, kind, dmax, rt) result(ok)
    integer, intent(in) :: n, kind(n)
    real(dp), intent(in) :: x(n), z(n), dmax
    type(rates), intent(in) :: rt
    logical :: ok
    integer :: i, nbad
    real(dp) :: d2
    d2 = dmax * dmax
    nbad = 0
    !$omp parallel do schedule(static) reduction(+:nbad)
    do i = 1, n
      if (kind(i) /= rt%kb(i)) then
        nbad = nbad + 1
      else if ((x(i) - rt%xb(i))**2 + (z(i) - rt%zb(i))**2 > d2) then
        nbad = nbad + 1
      end if
    end do
    !$omp end parallel do
    ok = nbad == 0
  end function list_valid

  ! Verlet list (Verlet 1967) of the half stencil: cells of (support + skin) h sorted as
  ! in build_cell_list; for each sorted slot, the later slots of its own cell and the cell
  ! above and the slots of the three cells of the next column within (support + skin) h,
  ! pairs of two boundary particles left out (SPHysics ac_2D). Counted, then filled.
  subroutine build_verlet_list(n, x, z, kind, s, rt)
    integer, intent(in) :: n, kind(n)
    real(dp), intent(in) :: x(n), z(n)
    type(sph_settings), intent(in) :: s
    type(rates), intent(inout) :: rt
    integer :: na, sa, sb, k, s1, s2, c, stride, cnt, cntw, nt, it, nblock, i, fill
    real(dp) :: rl, rl2, xa, za
    logical :: fa, fb
    rl = cell_size(s) + s%skin * s%h
    call build_cell_list(n, x, z, kind, s%xmin, s%xmax, s%zmin, s%zmax, rl, &
                         s%search == SEARCH_ALL_PAIRS, rt%cl)
    na = rt%cl%nact
    stride = rt%cl%stride
    rl2 = rl * rl
    do fill = 0, 1
      !$omp parallel do schedule(static) private(i, sb, k, s1, s2, c, cnt, cntw, xa, za, fa, fb)
      do sa = 1, na
        i = rt%cl%order(sa)
        xa = x(i); za = z(i)
        fa = kind(i) == KIND_FLUID
        c = rt%cl%cell(sa)
        cnt = 0
        cntw = 0
        s1 = sa + 1
        s2 = rt%cl%start(c + 2) - 1
        do k = 1, 2
          if (k == 2) then
            s1 = rt%cl%start(c + stride - 1)
            s2 = rt%cl%start(c + stride + 2) - 1
          end if
          do sb = s1, s2
            fb = kind(rt%cl%order(sb)) == KIND_FLUID
            if (.not. (fa .or. fb)) cycle
            if ((xa - x(rt%cl%order(sb)))**2 + (za - z(rt%cl%order(sb)))**2 >= rl2) cycle
            if (fa .and. fb) then
              if (fill == 1) rt%vlist(rt%vstart(sa) + cnt) = sb
              cnt = cnt + 1
            else
              if (fill == 1) rt%vlist(rt%vsplit(sa) + cntw) = sb
              cntw = cntw + 1
            end if
          end do
        end do
        if (fill == 0) then
          rt%vstart(sa + 1) = cnt + cntw
          rt%vsplit(sa) = cnt
        end if
      end do
      !$omp end parallel do
      if (fill == 0) then
        rt%vstart(1) = 1
        rt%maxc = 1
        do sa = 1, na
          rt%maxc = max(rt%maxc, rt%vstart(sa + 1))
          rt%vsplit(sa) = rt%vstart(sa) + rt%vsplit(sa)
          rt%vstart(sa + 1) = rt%vstart(sa) + rt%vstart(sa + 1)
        end do
        if (size(rt%vlist) < rt%vstart(na + 1) - 1) then
          deallocate(rt%vlist)
          allocate(rt%vlist(rt%vstart(na + 1) - 1 + n))
        end if
      end if
    end do
    ! thread shares of whole blocks; partners reach forward only
    nt = size(rt%lo)
    nblock = (na + BLOCK - 1) / BLOCK
    do it = 1, nt
      rt%lo(it) = ((it - 1) * nblock / nt) * BLOCK + 1
      rt%hi(it) = min((it * nblock / nt) * BLOCK, na)
      rt%reach(it) = rt%hi(it)
      do sa = rt%lo(it), rt%hi(it)
        if (rt%vstart(sa + 1) > rt%vstart(sa)) &
          rt%reach(it) = max(rt%reach(it), maxval(rt%vlist(rt%vstart(sa):rt%vstart(sa + 1) - 1)))
      end do
    end do
    rt%xb = x
    rt%zb = z
    rt%kb = kind
    rt%listed = .true.
    rt%builds = rt%builds + 1
  end subroutine build_verlet_list

  ! The pair sums of the sorted particles lo..hi with their partners of the half stencil
  ! (later particles of the own cell and the cell above, then the three cells of the next
  ! column): continuity (B.1), momentum (B.2, eq. 10) with the artificial viscosity
  ! (eqs. 14-16), laminar viscosity (eq. 11), SPS stress divergence, repulsive wall force
  ! (Monaghan & Kos 1999), XSPH (eq. 13) and the velocity gradient for the SPS stress.
  ! Sums of particle a stay in scalars; partner b is updated in acc. Explicit-shape
  ! arrays: the compiler may keep their addresses in registers (no aliasing).
  ! Each particle first collects its partners within the support (a branch-free
  ! compaction) in two lists, fluid-fluid pairs and pairs with a wall particle; the
  ! fluid-fluid list, most pairs, runs the same sums with the wall terms dropped
  ! (fl = 1, m_b in every sum), the other list the general form.
  subroutine pair_block(lo, hi, na, nstart, start, cell, stride, use_list, nlist, vstart, &
                        vsplit, vlist, xs, zs, us, ws, uvs, wvs, rs, ms, wm, &
                        ir, pr2, cs, fl, kp, nxs, nzs, txx, txz, tzz, tc, repulsive, sps, &
                        viscous, lo_shao, h, alpha, beta, eta2, nu, nu_wall, vbf, dx, c0, g, &
                        h_swl, xwall, cwall, tab, maxc, acc, vmax, ddp, df)
    integer, intent(in) :: lo, hi, na, nstart, start(0:nstart - 1), cell(na), stride, maxc, &
                           nlist, vstart(na + 1), vsplit(na), vlist(nlist)
    logical, intent(in) :: use_list
    real(dp), intent(in) :: xs(na), zs(na), us(na), ws(na), uvs(na), wvs(na), rs(na), &
                            ms(na), wm(na), ir(na), pr2(na), cs(na), fl(na), kp(na), &
                            nxs(na), nzs(na), txx(na), txz(na), tzz(na), tc(na)
    logical, intent(in) :: repulsive, sps, viscous, lo_shao
    real(dp), intent(in) :: h, alpha, beta, eta2, nu, nu_wall, vbf, dx, c0, g, h_swl, xwall, &
                            cwall
    type(kernel_table), intent(in) :: tab
    real(dp), intent(inout) :: acc(NQ, na), vmax
    type(diffusion_params), intent(in) :: ddp   ! density diffusion (density_diffusion.f90)
    real(dp), intent(in) :: df(na)              ! its factor per slot (rates%df)
    integer :: nb(maxc), nw(maxc)
    integer :: sa, sb, j, m, mw, c, k, s1, s2, it
    real(dp) :: xa, za, ua, wa, ra, pa2, ca, fla, wma, ma, ira, txa, txza, tza, r2max, kpa, &
                drx, drz, r2, ts, wk, fk, dvx, dvz, vr, mu, rsum, pia, pij, fx, fz, fxa, fza, &
                fxb, fzb, nuab, xk, gx, gz, vb, sum_ax, sum_az, sum_dr, sum_xu, sum_xw, &
                sum_bx, sum_bz, sum_ux, sum_uz, sum_wx, sum_wz, sum_mu, mb, dfk, &
                sum_cr, sum_fr, tca, fab, iwr, xfb, vmx, uva, wva, dtx, dtz
    integer :: near, ff, side
    r2max = tab%r2max
    iwr = tab%inv_wref
    vmx = vmax
    do sa = lo, hi
      fla = fl(sa)
      kpa = kp(sa)
      xa = xs(sa); za = zs(sa); ua = us(sa); wa = ws(sa); ra = rs(sa)
      uva = uvs(sa); wva = wvs(sa)
      pa2 = pr2(sa); ca = cs(sa); wma = wm(sa); ma = ms(sa); ira = ir(sa)
      txa = txx(sa); txza = txz(sa); tza = tzz(sa); tca = tc(sa)
      c = cell(sa)
      m = 0
      mw = 0
      if (use_list) then
        ! the Verlet list holds no pair of two boundary particles, its fluid-fluid pairs
        ! first
        do k = vstart(sa), vsplit(sa) - 1
          sb = vlist(k)
          drx = xa - xs(sb)
          drz = za - zs(sb)
          nb(m + 1) = sb
          m = m + merge(1, 0, drx * drx + drz * drz < r2max)
        end do
        do k = vsplit(sa), vstart(sa + 1) - 1
          sb = vlist(k)
          drx = xa - xs(sb)
          drz = za - zs(sb)
          nw(mw + 1) = sb
          mw = mw + merge(1, 0, drx * drx + drz * drz < r2max)
        end do
      end if
      s1 = sa + 1
      s2 = start(c + 2) - 1
      do k = 1, merge(0, 2, use_list)
        if (k == 2) then
          s1 = start(c + stride - 1)
          s2 = start(c + stride + 2) - 1
        end if
        do sb = s1, s2
          drx = xa - xs(sb)
          drz = za - zs(sb)
          r2 = drx * drx + drz * drz
          ! 0/1 by arithmetic, not branches (about 2 in 3 candidates are rejected, in no
          ! predictable pattern)
          near = merge(1, 0, r2 < r2max) * merge(1, 0, kpa + kp(sb) > 0.5_dp)
          ff = merge(1, 0, fla + fl(sb) > 1.5_dp)
          nb(m + 1) = sb
          nw(mw + 1) = sb
          m = m + near * ff
          mw = mw + near * (1 - ff)
        end do
      end do
      sum_ax = 0.0_dp; sum_az = 0.0_dp; sum_dr = 0.0_dp; sum_xu = 0.0_dp; sum_xw = 0.0_dp
      sum_bx = 0.0_dp; sum_bz = 0.0_dp; sum_ux = 0.0_dp; sum_uz = 0.0_dp; sum_wx = 0.0_dp
      sum_wz = 0.0_dp; sum_mu = 0.0_dp; sum_cr = 0.0_dp; sum_fr = 0.0_dp
      ! fluid-fluid pairs: the general loop below with fl_a = fl_b = 1, w_b = m_b
      do j = 1, m
        sb = nb(j)
        drx = xa - xs(sb)
        drz = za - zs(sb)
        r2 = drx * drx + drz * drz
        dvx = ua - us(sb)
        dvz = wa - ws(sb)
        ts = r2 * tab%inv_dr2
        it = int(ts)
        ts = ts - real(it, dp)
        wk = tab%wf(1, it) + ts * (tab%wf(1, it + 1) - tab%wf(1, it))
        fk = tab%wf(2, it) + ts * (tab%wf(2, it + 1) - tab%wf(2, it))
        vr = dvx * drx + dvz * drz
        mb = ms(sb)
        ! (B.1)
        sum_dr = sum_dr + mb * fk * vr
        acc(QDR, sb) = acc(QDR, sb) + ma * fk * vr
        if (ddp%kind /= DD_NONE) then   ! delta-SPH (density_diffusion.f90)
          sum_dr = sum_dr + df(sa) * density_diffusion_rate(ddp, ra, rs(sb), drz, fk, mb)
          acc(QDR, sb) = acc(QDR, sb) + df(sb) * density_diffusion_rate(ddp, rs(sb), ra, &
                                                                        -drz, fk, ma)
        end if
        ! (eqs. 14-15)
        mu = h * vr / (r2 + eta2)
        sum_mu = max(sum_mu, abs(mu))
        acc(QMU, sb) = max(acc(QMU, sb), abs(mu))
        vmx = max(vmx, mu)
        mu = min(mu, 0.0_dp)
        rsum = 1.0_dp / (ra + rs(sb))
        pia = (-alpha * 0.5_dp * (ca + cs(sb)) * mu + beta * mu * mu) * 2.0_dp * rsum
        ! Monaghan (2000) tensile term (R_a + R_b) (W_ab / W(r_ref))^4
        fab = wk * iwr
        fab = fab * fab
        fab = fab * fab
        ! (B.2, eq. 10, eq. 16)
        pij = -(pa2 + pr2(sb) + (tca + tc(sb)) * fab + pia) * fk
        fx = pij * drx
        fz = pij * drz
        if (sps) then
          fx = fx + fk * ((txa + txx(sb)) * drx + (txza + txz(sb)) * drz)
          fz = fz + fk * ((txza + txz(sb)) * drx + (tza + tzz(sb)) * drz)
        end if
        fxa = mb * fx
        fza = mb * fz
        fxb = -ma * fx
        fzb = -ma * fz
        if (viscous .and. lo_shao) then
          ! Lo & Shao (2002) as SPHysics (viscosity_laminar_2D):
          ! 4 nu (r . grad W) / ((rho_a + rho_b) (r^2 + eta^2)) v_ab
          nuab = 4.0_dp * nu * fk * r2 * rsum / (r2 + eta2)
          fxa = fxa + mb * nuab * dvx
          fza = fza + mb * nuab * dvz
          fxb = fxb - ma * nuab * dvx
          fzb = fzb - ma * nuab * dvz
        else if (viscous) then
          ! (eq. 11) 2 nu F v_ab / rho_b
          nuab = 2.0_dp * fk * nu
          fxa = fxa + mb * nuab * dvx * ir(sb)
          fza = fza + mb * nuab * dvz * ir(sb)
          fxb = fxb - ma * nuab * dvx * ira
          fzb = fzb - ma * nuab * dvz * ira
        end if
        sum_ax = sum_ax + fxa
        sum_az = sum_az + fza
        acc(QAX, sb) = acc(QAX, sb) + fxb
        acc(QAZ, sb) = acc(QAZ, sb) + fzb
        ! (eq. 13)
        xk = 2.0_dp * wk * rsum
        sum_xu = sum_xu - mb * xk * dvx
        sum_xw = sum_xw - mb * xk * dvz
        acc(QXU, sb) = acc(QXU, sb) + ma * xk * dvx
        acc(QXW, sb) = acc(QXW, sb) + ma * xk * dvz
        if (sps) then
          ! velocity gradient: the b sums use m_a/rho_a, the a sums m_b/rho_b
          dfk = -fk
          gx = dfk * drx
          gz = dfk * drz
          vb = mb * ir(sb)
          sum_ux = sum_ux + vb * dvx * gx
          sum_uz = sum_uz + vb * dvx * gz
          sum_wx = sum_wx + vb * dvz * gx
          sum_wz = sum_wz + vb * dvz * gz
          vb = ma * ira
          acc(QUX, sb) = acc(QUX, sb) + vb * dvx * gx
          acc(QUZ, sb) = acc(QUZ, sb) + vb * dvx * gz
          acc(QWX, sb) = acc(QWX, sb) + vb * dvz * gx
          acc(QWZ, sb) = acc(QWZ, sb) + vb * dvz * gz
        end if
      end do
      ! pairs with a wall particle: the general form
      do j = 1, mw
        sb = nw(j)
        drx = xa - xs(sb)
        drz = za - zs(sb)
        r2 = drx * drx + drz * drz
        dvx = ua - us(sb)
        dvz = wa - ws(sb)
        ! the velocity difference of the viscous terms (mDBC2: the wall's viscous velocity)
        dtx = uva - uvs(sb)
        dtz = wva - wvs(sb)
        if (repulsive) then
          if (fla + fl(sb) == 1.0_dp) then
            ! Monaghan & Kos (1999) force on the fluid partner along the wall normal (its
            ! reach psi < 2h, |xi| < dx is cut at the kernel support r < 2h, where R P ~ 0)
            if (fla == 1.0_dp) then
              call repulsive_force(drx, drz, dvx, dvz, nxs(sb), nzs(sb), za, zs(sb), &
                                   us(sb), ws(sb), dx, h, c0, ca, g, h_swl, fx, fz, side)
              sum_cr = sum_cr + merge(1.0_dp, 0.0_dp, side < 0)
              sum_fr = sum_fr + merge(1.0_dp, 0.0_dp, side > 0)
              sum_ax = sum_ax + fx
              sum_az = sum_az + fz
              sum_bx = sum_bx + fx
              sum_bz = sum_bz + fz
            else
              call repulsive_force(-drx, -drz, -dvx, -dvz, nxs(sa), nzs(sa), zs(sb), za, &
                                   ua, wa, dx, h, c0, cs(sb), g, h_swl, fx, fz, side)
              acc(QCR, sb) = acc(QCR, sb) + merge(1.0_dp, 0.0_dp, side < 0)
              acc(QFR, sb) = acc(QFR, sb) + merge(1.0_dp, 0.0_dp, side > 0)
              acc(QAX, sb) = acc(QAX, sb) + fx
              acc(QAZ, sb) = acc(QAZ, sb) + fz
              acc(QBX, sb) = acc(QBX, sb) + fx
              acc(QBZ, sb) = acc(QBZ, sb) + fz
            end if
          end if
        end if
        ! kernel W and F from the table (table_lookup of kernels.f90, inlined by hand)
        ts = r2 * tab%inv_dr2
        it = int(ts)
        ts = ts - real(it, dp)
        wk = tab%wf(1, it) + ts * (tab%wf(1, it + 1) - tab%wf(1, it))
        fk = tab%wf(2, it) + ts * (tab%wf(2, it + 1) - tab%wf(2, it))
        vr = dvx * drx + dvz * drz
        ! (B.1) d rho_a/dt = sum_b m_b v_ab . grad_a W_ab (and the same for b); the fluid
        ! partner's term times cwall (continuity_walls), the wall's own always
        sum_dr = sum_dr + (1.0_dp - fla + fla * cwall) * wm(sb) * fk * vr
        acc(QDR, sb) = acc(QDR, sb) + (1.0_dp - fl(sb) + fl(sb) * cwall) * wma * fk * vr
        if (ddp%walls) then   ! delta-SPH with wall neighbours, fluid partner only (df = 1)
          sum_dr = sum_dr + fla * density_diffusion_rate(ddp, ra, rs(sb), drz, fk, wm(sb))
          acc(QDR, sb) = acc(QDR, sb) + fl(sb) * density_diffusion_rate(ddp, rs(sb), ra, &
                                                                        -drz, fk, wma)
        end if
        ! (eqs. 14-15) Monaghan artificial viscosity, for approaching pairs only, times
        ! vbf (DualSPHysics' ViscoBoundFactor; 1 in SPHysics)
        mu = h * (dtx * drx + dtz * drz) / (r2 + eta2)
        sum_mu = max(sum_mu, abs(mu))
        acc(QMU, sb) = max(acc(QMU, sb), abs(mu))
        vmx = max(vmx, mu)
        mu = min(mu, 0.0_dp)
        rsum = 1.0_dp / (ra + rs(sb))
        pia = vbf * (-alpha * 0.5_dp * (ca + cs(sb)) * mu + beta * mu * mu) * 2.0_dp * rsum
        ! Monaghan (2000) tensile term; with dynamic walls on fluid-wall pairs too (SPHysics
        ! celij_BC_Dalrymple); repulsive walls carry no mass here (wm = 0)
        fab = wk * iwr
        fab = fab * fab
        fab = fab * fab
        ! (B.2, eq. 10, eq. 16) pressure gradient and artificial viscosity, per unit mass
        pij = -(pa2 + pr2(sb) + (tca + tc(sb)) * fab + pia) * fk
        fx = pij * drx
        fz = pij * drz
        if (sps) then
          ! SPS: (tau_a/rho_a^2 + tau_b/rho_b^2) . grad_a W_ab
          fx = fx + fk * ((txa + txx(sb)) * drx + (txza + txz(sb)) * drz)
          fz = fz + fk * ((txza + txz(sb)) * drx + (tza + tzz(sb)) * drz)
        end if
        fxa = wm(sb) * fx
        fza = wm(sb) * fz
        fxb = -wma * fx
        fzb = -wma * fz
        if (viscous .and. repulsive) then
          ! wall viscosity of repulsive walls as SPHysics v2.2 (celij_BC_Monaghan): the fluid
          ! particle f feels V_f nu_wall (r . grad W)/(r^2 + eta^2) v_fw, its own volume V_f
          ! (the wall particles carry none)
          nuab = nu_wall * fk * r2 / (r2 + eta2)
          fxa = fxa + ma * ira * nuab * dtx
          fza = fza + ma * ira * nuab * dtz
          fxb = fxb - ms(sb) * ir(sb) * nuab * dtx
          fzb = fzb - ms(sb) * ir(sb) * nuab * dtz
        else if (viscous .and. lo_shao) then
          ! dynamic walls, SPHysics' laminar viscosity (Lo & Shao 2002) with the fluid's nu
          ! (times vbf, as DualSPHysics)
          nuab = 4.0_dp * vbf * nu * fk * r2 * rsum / (r2 + eta2)
          fxa = fxa + wm(sb) * nuab * dtx
          fza = fza + wm(sb) * nuab * dtz
          fxb = fxb - wma * nuab * dtx
          fzb = fzb - wma * nuab * dtz
        else if (viscous) then
          ! (eq. 11 in B.2) laminar viscosity 2 nu F v_ab / rho_b with the wall nu (every
          ! pair of this list has a wall particle)
          nuab = 2.0_dp * fk * nu_wall
          fxa = fxa + ms(sb) * nuab * dtx * ir(sb)
          fza = fza + ms(sb) * nuab * dtz * ir(sb)
          fxb = fxb - ma * nuab * dtx * ira
          fzb = fzb - ma * nuab * dtz * ira
        end if
        sum_ax = sum_ax + fxa
        sum_az = sum_az + fza
        acc(QAX, sb) = acc(QAX, sb) + fxb
        acc(QAZ, sb) = acc(QAZ, sb) + fzb
        if (fla + fl(sb) < 2.0_dp) then
          ! fluid-wall pair: work of the boundary on the fluid
          sum_bx = sum_bx + (1.0_dp - fl(sb)) * fxa
          sum_bz = sum_bz + (1.0_dp - fl(sb)) * fza
          acc(QBX, sb) = acc(QBX, sb) + (1.0_dp - fla) * fxb
          acc(QBZ, sb) = acc(QBZ, sb) + (1.0_dp - fla) * fzb
        end if
        ! (eq. 13) XSPH: sum_b 2 m_b/(rho_a+rho_b) (v_b - v_a) W_ab over fluid neighbours
        ! and, with xwall = 1, dynamic wall particles with their own (paddle) velocity
        xk = 2.0_dp * wk * rsum
        xfb = fl(sb) + xwall * (1.0_dp - fl(sb))
        sum_xu = sum_xu - xfb * ms(sb) * xk * dvx
        sum_xw = sum_xw - xfb * ms(sb) * xk * dvz
        xfb = fla + xwall * (1.0_dp - fla)
        acc(QXU, sb) = acc(QXU, sb) + xfb * ma * xk * dvx
        acc(QXW, sb) = acc(QXW, sb) + xfb * ma * xk * dvz
        if (sps) then
          ! velocity gradient (eq. 9 form), sum_b m_b/rho_b (v_b - v_a) grad_a W_ab
          gx = -fk * drx
          gz = -fk * drz
          vb = wm(sb) * ir(sb)
          sum_ux = sum_ux + vb * dtx * gx
          sum_uz = sum_uz + vb * dtx * gz
          sum_wx = sum_wx + vb * dtz * gx
          sum_wz = sum_wz + vb * dtz * gz
          vb = wma * ira
          acc(QUX, sb) = acc(QUX, sb) + vb * dtx * gx
          acc(QUZ, sb) = acc(QUZ, sb) + vb * dtx * gz
          acc(QWX, sb) = acc(QWX, sb) + vb * dtz * gx
          acc(QWZ, sb) = acc(QWZ, sb) + vb * dtz * gz
        end if
      end do
      acc(QAX, sa) = acc(QAX, sa) + sum_ax
      acc(QAZ, sa) = acc(QAZ, sa) + sum_az
      acc(QDR, sa) = acc(QDR, sa) + sum_dr
      acc(QXU, sa) = acc(QXU, sa) + sum_xu
      acc(QXW, sa) = acc(QXW, sa) + sum_xw
      acc(QBX, sa) = acc(QBX, sa) + sum_bx
      acc(QBZ, sa) = acc(QBZ, sa) + sum_bz
      acc(QUX, sa) = acc(QUX, sa) + sum_ux
      acc(QUZ, sa) = acc(QUZ, sa) + sum_uz
      acc(QWX, sa) = acc(QWX, sa) + sum_wx
      acc(QWZ, sa) = acc(QWZ, sa) + sum_wz
      acc(QMU, sa) = max(acc(QMU, sa), sum_mu)
      acc(QCR, sa) = acc(QCR, sa) + sum_cr
      acc(QFR, sa) = acc(QFR, sa) + sum_fr
    end do
    vmax = vmx
  end subroutine pair_block

  ! A wall particle (dynamic: only they are in the sorted arrays with fl = 0 here) within
  ! the kernel support of slot sa: the 3 x 3 cells around its cell (the cell list's, made
  ! with the Verlet skin, so the support stays inside them while the list is reused).
  logical function wall_within_support(rt, sa, r2max) result(near)
    type(rates), intent(in) :: rt
    integer, intent(in) :: sa
    real(dp), intent(in) :: r2max
    integer :: d, s1, s2, sb
    near = .false.
    do d = -1, 1
      call row_range(rt%cl, rt%cl%cell(sa), d, s1, s2)
      do sb = s1, s2
        if (rt%fl(sb) /= 0.0_dp) cycle
        if ((rt%xs(sa) - rt%xs(sb))**2 + (rt%zs(sa) - rt%zs(sb))**2 < r2max) then
          near = .true.
          return
        end if
      end do
    end do
  end function wall_within_support

  ! mDBC2's no-penetration correction of a fluid particle (DualSPHysics v5.4, NoPenetration
  ! with SlipMode no_slip / free_slip: JSphCpu::InteractionForcesFluid and ComputeNoPenVel).
  ! Over the dynamic wall particles b of the first layer (|2 d_b n_b| < 1.75 dp, the vector
  ! to the ghost node) within 1.25 dp of fluid particle a whose distance from b along n_b is
  ! below 0.75 |2 d_b n_b|, and for each component k (x, z) with |n_k| > 0.001 dp and
  ! r_k n_k < 0.75, r = x_a - x_b: where the relative velocity v_k = (v_a - v_b)_k moves
  ! towards the wall (v_k n_k < 0), delta_k -= (3 - 4 max(|r_k / n_k|, 0.25)) v_k n_k^2 and
  ! the wall counts; the correction is delta_k over the count (0 where none counts).
  ! As written there, r_k n_k and r_k / n_k are taken in metres, not in units of dp: below
  ! dp = 0.25 m the factor is 2 wherever |r_k| < 0.25 |n_k| m, a reflection of v_k n_k.
  ! The integrators (integrators.f90) then set v_k = v_k^n + delta_k and the step's
  ! displacement to dt v_k.
  subroutine no_penetration_shift(rt, sa, n, dwall, dx, r2max, du, dw)
    type(rates), intent(in) :: rt
    integer, intent(in) :: sa, n
    real(dp), intent(in) :: dwall(n), dx, r2max
    real(dp), intent(out) :: du, dw
    ! DualSPHysics' thresholds: within 1.25 dp, the first layer (|boundnor| < 1.75 dp),
    ! normal distance below 0.75 |boundnor|, a component of the normal above 0.001 dp,
    ! r_k n_k below 0.75 (m); the factor's lower bound of |r_k / n_k| (m)
    real(dp), parameter :: REACH = 1.25_dp, LAYER = 1.75_dp, NORMAL = 0.75_dp, &
                           COMP = 1.0e-3_dp, RN_MAX = 0.75_dp, RATIO_MIN = 0.25_dp
    integer :: d, s1, s2, sb
    real(dp) :: rx, rz, r2, bn, cx, cz, sx, sz
    cx = 0.0_dp; cz = 0.0_dp; sx = 0.0_dp; sz = 0.0_dp
    do d = -1, 1
      call row_range(rt%cl, rt%cl%cell(sa), d, s1, s2)
      do sb = s1, s2
        if (rt%fl(sb) /= 0.0_dp) cycle
        rx = rt%xs(sa) - rt%xs(sb)
        rz = rt%zs(sa) - rt%zs(sb)
        r2 = rx * rx + rz * rz
        if (.not. (r2 < r2max .and. r2 < (REACH * dx)**2)) cycle
        bn = 2.0_dp * dwall(rt%cl%order(sb))
        if (.not. (bn < LAYER * dx .and. rt%nxs(sb) * rx + rt%nzs(sb) * rz < NORMAL * bn)) cycle
        if (rx * rt%nxs(sb) < RN_MAX .and. abs(rt%nxs(sb)) > COMP * dx) &
          call towards(rt%us(sa) - rt%us(sb), rt%nxs(sb), rx, cx, sx)
        if (rz * rt%nzs(sb) < RN_MAX .and. abs(rt%nzs(sb)) > COMP * dx) &
          call towards(rt%ws(sa) - rt%ws(sb), rt%nzs(sb), rz, cz, sz)
      end do
    end do
    du = 0.0_dp
    dw = 0.0_dp
    if (cx > 0.0_dp) du = sx / cx
    if (cz > 0.0_dp) dw = sz / cz

  contains

    ! One component: relative velocity v, unit normal's component nk, separation rk.
    pure subroutine towards(v, nk, rk, cnt, sh)
      real(dp), intent(in) :: v, nk, rk
      real(dp), intent(inout) :: cnt, sh
      if (.not. v * nk < 0.0_dp) return
      cnt = cnt + 1.0_dp
      sh = sh - (3.0_dp - 4.0_dp * max(abs(rk / nk), RATIO_MIN)) * v * nk * nk
    end subroutine towards

  end subroutine no_penetration_shift

end module sph_forces
