! Modified dynamic boundary conditions, mDBC (English et al. 2022, Comput. Part. Mech. 9,
! 1-15; DualSPHysics' Boundary = 2 with SlipMode = 1, "DBC vel = 0"). The density of each
! dynamic wall particle b is no longer integrated from its continuity equation: it comes
! from the fluid around its ghost node, its mirror image across the solid surface,
! x_g = x_b + 2 d_b n_b (d_b: depth of the particle behind the surface, n_b: unit normal
! into the fluid). At the ghost node the density and its gradient are the first-order
! consistent interpolation of the fluid particles j (Liu & Liu 2006; English et al. 2022
! eqs. 13-15):
!   A [rho_g, -d rho/dx, -d rho/dz]^T = sum_j m_j [W_gj, dW_gj/dx_g, dW_gj/dz_g]^T,
!   A = sum_j V_j [W_gj, dW_gj/dx_g, dW_gj/dz_g]^T [1, x_g - x_j, z_g - z_j], V_j = m_j/rho_j,
! and the wall particle takes rho_b = rho_g + grad rho . (x_b - x_g) (eq. 16). Where
! |det A| < 1e-3 (A is dimensionless in 2D), or where A is ill-conditioned, the zeroth-order
! Shepard value sum_j m_j W_gj / sum_j V_j W_gj is used (as DualSPHysics v5.4's mDBC, which
! takes the first order only where the infinity-norm condition number is at most 50; here
! of A scaled to dimensionless entries, S A S^-1 with S = diag(1, dx, dx)), and rho0 where
! no fluid particle is within the support of the ghost node. With dbc_floor (the default) the result is floored at rho0, as
! every dynamic wall density (DualSPHysics floors its boundary densities at rho0 after each
! step): near the shoreline the extrapolation across a thin swash layer otherwise reaches
! 700 kg/m3, and the wall pulls the fluid in.
! The velocity a wall particle shows the fluid in the pair sums (DualSPHysics' SlipMode):
! its prescribed one, zero or the paddle's (1, "DBC vel = 0"); 2 v_m - v_g, v_m the
! prescribed and v_g the Shepard-interpolated fluid velocity at the ghost node (2, no-slip:
! the velocity vanishes on the surface between them); or, on fixed walls, v_g with its normal
! part reversed, v_g - 2 (v_g . n) n, and on moving ones (2 v_m . n - v_g . n) n (3, free
! slip: no penetration, no tangential friction on fixed walls). The particle's own velocity,
! which moves it, stays the prescribed one.
module sph_mdbc
  use pywrap_kinds, only: dp
  use sph_types, only: sph_settings, KIND_FLUID, KIND_REMOVED, KIND_MOVING, SLIP_NO_SLIP, &
                       SLIP_FREE_SLIP
  use sph_kernels, only: kernel_table, table_lookup, kernel_support
  use sph_neighbours, only: cell_list, build_cell_list, row_range, cell_of
  implicit none
  private
  public :: mdbc_densities, DET_LIMIT

  ! English et al. (2022): below it the first-order system is taken as singular
  real(dp), parameter :: DET_LIMIT = 1.0e-3_dp
  ! DualSPHysics v5.4 (mDBC): above it the first-order system is taken as ill-conditioned
  real(dp), parameter :: COND_LIMIT = 50.0_dp

contains

  ! Density of every dynamic wall particle from its ghost node (eqs. 13-16 above), and the
  ! velocity (ub, wb) it shows the fluid (the slip modes above; ub, wb = u, w for fluid
  ! particles); fluid densities are left unchanged.
  subroutine mdbc_densities(n, x, z, u, w, rho, mass, kind, nxb, nzb, dwall, s, tab, ub, wb)
    integer, intent(in) :: n, kind(n)
    real(dp), intent(in) :: x(n), z(n), u(n), w(n), mass(n), nxb(n), nzb(n), dwall(n)
    real(dp), intent(inout) :: rho(n)
    real(dp), intent(out) :: ub(n), wb(n)
    type(sph_settings), intent(in) :: s
    type(kernel_table), intent(in) :: tab
    type(cell_list) :: cl
    real(dp), allocatable :: rnew(:)
    integer :: b, j, sb, d, s1, s2, c
    real(dp) :: xg, zg, rx, rz, r2, wk, fk, v, a(3, 3), rhs(3), sol(3), det, ug, wg, vn, vm
    call build_cell_list(n, x, z, kind, s%xmin, s%xmax, s%zmin, s%zmax, &
                         kernel_support(s%kernel) * s%h, .false., cl)
    allocate(rnew(n))
    rnew = rho
    ub = u
    wb = w
    !$omp parallel do schedule(dynamic, 64) default(shared) &
    !$omp private(b, j, sb, d, s1, s2, c, xg, zg, rx, rz, r2, wk, fk, v, a, rhs, sol, det, ug, &
    !$omp wg, vn, vm)
    do b = 1, n
      if (kind(b) == KIND_FLUID .or. kind(b) == KIND_REMOVED) cycle
      ug = 0.0_dp
      wg = 0.0_dp
      xg = x(b) + 2.0_dp * dwall(b) * nxb(b)
      zg = z(b) + 2.0_dp * dwall(b) * nzb(b)
      a = 0.0_dp
      rhs = 0.0_dp
      c = cell_of(cl, xg, zg)
      do d = -1, 1
        call row_range(cl, c, d, s1, s2)
        do sb = s1, s2
          j = cl%order(sb)
          if (kind(j) /= KIND_FLUID) cycle
          rx = xg - x(j)
          rz = zg - z(j)
          r2 = rx * rx + rz * rz
          if (r2 >= tab%r2max) cycle
          call table_lookup(tab, r2, wk, fk)
          ! m_j [W, dW/dx_g, dW/dz_g] and V_j times the same against [1, x_g - x_j, z_g - z_j]
          rhs = rhs + mass(j) * [wk, fk * rx, fk * rz]
          v = mass(j) / rho(j)
          a(:, 1) = a(:, 1) + v * [wk, fk * rx, fk * rz]
          a(:, 2) = a(:, 2) + v * rx * [wk, fk * rx, fk * rz]
          a(:, 3) = a(:, 3) + v * rz * [wk, fk * rx, fk * rz]
          ug = ug + v * wk * u(j)
          wg = wg + v * wk * w(j)
        end do
      end do
      if (a(1, 1) <= 0.0_dp) then
        rnew(b) = s%rho0   ! no fluid within the support of the ghost node
        cycle
      end if
      det = det3(a)
      if (abs(det) >= DET_LIMIT .and. condition(a, det, s%dx) <= COND_LIMIT) then
        sol = solve3(a, rhs, det)
        ! sol = [rho_g, -d rho/dx, -d rho/dz]; x_b - x_g = -2 d_b n_b
        rnew(b) = sol(1) + 2.0_dp * dwall(b) * (sol(2) * nxb(b) + sol(3) * nzb(b))
      else
        rnew(b) = rhs(1) / a(1, 1)
      end if
      if (s%dbc_floor) rnew(b) = max(rnew(b), s%rho0)
      ug = ug / a(1, 1)
      wg = wg / a(1, 1)
      if (s%mdbc_slip == SLIP_NO_SLIP) then
        ub(b) = 2.0_dp * u(b) - ug
        wb(b) = 2.0_dp * w(b) - wg
      else if (s%mdbc_slip == SLIP_FREE_SLIP) then
        vn = ug * nxb(b) + wg * nzb(b)
        if (kind(b) == KIND_MOVING) then
          vm = u(b) * nxb(b) + w(b) * nzb(b)
          ub(b) = (2.0_dp * vm - vn) * nxb(b)
          wb(b) = (2.0_dp * vm - vn) * nzb(b)
        else
          ub(b) = ug - 2.0_dp * vn * nxb(b)
          wb(b) = wg - 2.0_dp * vn * nzb(b)
        end if
      end if
    end do
    !$omp end parallel do
    rho = rnew
  end subroutine mdbc_densities

  ! Infinity-norm condition number of S a S^-1, S = diag(1, dx, dx) (dimensionless entries),
  ! det = det3(a), nonzero.
  pure function condition(a, det, dx) result(c)
    real(dp), intent(in) :: a(3, 3), det, dx
    real(dp) :: c, as(3, 3), ai(3, 3), sc(3), e(3)
    integer :: i, j
    sc = [1.0_dp, dx, dx]
    do j = 1, 3
      do i = 1, 3
        as(i, j) = sc(i) * a(i, j) / sc(j)
      end do
    end do
    do j = 1, 3   ! the inverse column by column (det(S a S^-1) = det)
      e = 0.0_dp
      e(j) = 1.0_dp
      ai(:, j) = solve3(as, e, det)
    end do
    c = maxval(sum(abs(as), 2)) * maxval(sum(abs(ai), 2))
  end function condition

  pure function det3(a) result(d)
    real(dp), intent(in) :: a(3, 3)
    real(dp) :: d
    d = a(1, 1) * (a(2, 2) * a(3, 3) - a(2, 3) * a(3, 2)) &
      - a(1, 2) * (a(2, 1) * a(3, 3) - a(2, 3) * a(3, 1)) &
      + a(1, 3) * (a(2, 1) * a(3, 2) - a(2, 2) * a(3, 1))
  end function det3

  ! Solution of a x = r by Cramer's rule (det: det3(a), nonzero).
  pure function solve3(a, r, det) result(x)
    real(dp), intent(in) :: a(3, 3), r(3), det
    real(dp) :: x(3), m(3, 3)
    integer :: k
    do k = 1, 3
      m = a
      m(:, k) = r
      x(k) = det3(m) / det
    end do
  end function solve3

end module sph_mdbc
