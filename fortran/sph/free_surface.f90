! Free surface. Surface particles are flagged by the divergence of position,
! div r = -sum_b (m_b/rho_b) r_ab . grad_a W_ab (2 inside a 2D fluid, < ~1.5 at the
! surface; Lee et al. 2008). The elevation eta(x) on a fixed grid is the top of the
! highest fluid particle of each x bin that has at least min_nb fluid neighbours within
! the kernel support, so isolated spray does not count. A third definition integrates the
! particle volumes over the depth (surface_elevation_volume): mass-conserving, as the
! depth-integrated Boussinesq eta is, and blind to how the surface particles are arranged.
module sph_free_surface
  use pywrap_kinds, only: dp
  use sph_types, only: sph_settings, KIND_FLUID, KIND_REMOVED, KIND_FIXED, KIND_MOVING
  use sph_kernels, only: kernel_table, table_lookup
  use sph_neighbours, only: cell_list, build_cell_list, row_range, cell_of
  use sph_forces, only: cell_size
  implicit none
  private
  public :: position_divergence, surface_elevation, surface_elevation_kernel, &
            surface_elevation_volume

contains

  ! Lee et al. (2008): div r of every active particle (all neighbours count).
  subroutine position_divergence(n, x, z, rho, mass, kind, s, tab, divr, nfluid_nb)
    integer, intent(in) :: n, kind(n)
    real(dp), intent(in) :: x(n), z(n), rho(n), mass(n)
    type(sph_settings), intent(in) :: s
    type(kernel_table), intent(in) :: tab
    real(dp), intent(out) :: divr(n)
    integer, intent(out) :: nfluid_nb(n)
    type(cell_list) :: cl
    integer :: sa, sb, a, b, dz, s1, s2, cnt
    real(dp) :: r2, wk, fk, d
    call build_cell_list(n, x, z, kind, s%xmin, s%xmax, s%zmin, s%zmax, cell_size(s), &
                         .false., cl)
    divr = 0.0_dp
    nfluid_nb = 0
    !$omp parallel do schedule(dynamic, 64) default(shared) &
    !$omp private(sa, sb, a, b, dz, s1, s2, cnt, r2, wk, fk, d)
    do sa = 1, cl%nact
      a = cl%order(sa)
      d = 0.0_dp
      cnt = 0
      do dz = -1, 1
        call row_range(cl, cl%cell(sa), dz, s1, s2)
        do sb = s1, s2
          b = cl%order(sb)
          if (b == a) cycle
          r2 = (x(a) - x(b))**2 + (z(a) - z(b))**2
          if (r2 >= tab%r2max) cycle
          call table_lookup(tab, r2, wk, fk)
          d = d - mass(b) / rho(b) * fk * r2
          if (kind(b) == KIND_FLUID) cnt = cnt + 1
        end do
      end do
      divr(a) = d
      nfluid_nb(a) = cnt
    end do
    !$omp end parallel do
  end subroutine position_divergence

  ! eta(x_g) = z_top + dz/2 - z_swl, z_top the highest counted particle within
  ! max(dxg/2, dz) of x_g (a window of at least two particle columns, so a bin is never
  ! empty on a flat surface); -huge marks an empty bin (Python turns it into NaN).
  subroutine surface_elevation(n, x, z, kind, nfluid_nb, min_nb, dz_top, z_swl, ng, xg, &
                               dxg, eta)
    integer, intent(in) :: n, kind(n), nfluid_nb(n), min_nb, ng
    real(dp), intent(in) :: x(n), z(n), dz_top, z_swl, xg(ng), dxg
    real(dp), intent(out) :: eta(ng)
    integer :: i, k, k1, k2
    real(dp) :: top(ng), hw
    top = -huge(1.0_dp)
    hw = max(0.5_dp * dxg, dz_top)
    do i = 1, n
      if (kind(i) /= KIND_FLUID) cycle
      if (nfluid_nb(i) < min_nb) cycle
      k1 = max(1, ceiling((x(i) - hw - xg(1)) / dxg) + 1)
      k2 = min(ng, floor((x(i) + hw - xg(1)) / dxg) + 1)
      do k = k1, k2
        top(k) = max(top(k), z(i))
      end do
    end do
    where (top > -huge(1.0_dp))
      eta = top + 0.5_dp * dz_top - z_swl
    elsewhere
      eta = -huge(1.0_dp)
    end where
  end subroutine surface_elevation

  ! Kernel level set: eta(x_g) = z* - z_swl where the kernel-interpolated fluid fraction
  ! sum_b (m_b/rho_b) W(x_g - x_b, z - z_b) over the counted fluid particles falls to 1/2,
  ! searched downward from above the highest counted particle near x_g (the column top of
  ! surface_elevation). Unbiased on a lattice (a half-space full to z* gives 1/2 at z*), and
  ! insensitive to the disorder of the surface particles that biases the column top upward.
  subroutine surface_elevation_kernel(n, x, z, rho, mass, kind, nfluid_nb, min_nb, s, tab, &
                                      ng, xg, top, eta)
    integer, intent(in) :: n, kind(n), nfluid_nb(n), min_nb, ng
    real(dp), intent(in) :: x(n), z(n), rho(n), mass(n), xg(ng), top(ng)
    type(sph_settings), intent(in) :: s
    type(kernel_table), intent(in) :: tab
    real(dp), intent(out) :: eta(ng)
    type(cell_list) :: cl
    integer, allocatable :: counted(:)
    integer :: k, j, nprobe, c, dzc, s1, s2, sb, b
    real(dp) :: zp, frac, prev, zprev, r2, wk, fk, dz, solid
    allocate(counted(n))
    do b = 1, n
      counted(b) = KIND_REMOVED
      if (kind(b) == KIND_FLUID .and. nfluid_nb(b) >= min_nb) counted(b) = KIND_FLUID
      if (kind(b) == KIND_FIXED .or. kind(b) == KIND_MOVING) counted(b) = KIND_FIXED
    end do
    call build_cell_list(n, x, z, counted, s%xmin, s%xmax, s%zmin, s%zmax, cell_size(s), &
                         .false., cl)
    dz = 0.1_dp * s%dx
    nprobe = nint(6.0_dp * s%dx / dz)
    !$omp parallel do schedule(dynamic, 8) default(shared) &
    !$omp private(k, j, zp, frac, solid, prev, zprev, c, dzc, s1, s2, sb, b, r2, wk, fk)
    do k = 1, ng
      eta(k) = -huge(1.0_dp)
      if (top(k) <= -huge(1.0_dp)) cycle
      prev = 0.0_dp
      zprev = top(k) + 2.5_dp * s%dx
      do j = 0, nprobe
        zp = top(k) + 2.5_dp * s%dx - j * dz
        c = cell_of(cl, xg(k), zp)
        frac = 0.0_dp
        solid = 0.0_dp
        do dzc = -1, 1
          call row_range(cl, c, dzc, s1, s2)
          do sb = s1, s2
            b = cl%order(sb)
            r2 = (xg(k) - x(b))**2 + (zp - z(b))**2
            if (r2 >= tab%r2max) cycle
            call table_lookup(tab, r2, wk, fk)
            if (counted(b) == KIND_FLUID) then
              frac = frac + mass(b) / rho(b) * wk
            else
              solid = solid + mass(b) / rho(b) * wk
            end if
          end do
        end do
        frac = frac / max(1.0_dp - solid, 0.2_dp)
        if (frac >= 0.5_dp) then
          if (j == 0) then
            eta(k) = zp - s%z_swl
          else
            eta(k) = zprev + (zp - zprev) * (0.5_dp - prev) / (frac - prev) - s%z_swl
          end if
          exit
        end if
        prev = frac
        zprev = zp
      end do
    end do
    !$omp end parallel do
  end subroutine surface_elevation_kernel

  ! Depth-integrated volume: the water depth at x_g is the fluid mass per unit length over
  ! rho0, D(x_g) = sum_b (m_b/rho0) w(x_g - x_b) (the volume the water would fill if it were
  ! incompressible, as in the Boussinesq model: the Tait compression, g d^2/(2 c0^2) of depth,
  ! is an artefact of the low c0 and is left out), with w the 1D cubic B-spline of knot
  ! spacing b = width (Monaghan 1992 eq. 2.5 in 1D with h = b, normalisation 2/(3b), support
  ! 2b). With b a whole number of dx it is a partition of unity on the initial lattice (b/dx
  ! interleaved families of shifts by b, each summing to 1), so a flat lattice gives
  ! D = depth exactly;
  ! eta = z_floor(x_g) + D - z_swl; z_floor is the lower edge of the fluid (the bed, plus
  ! the gap a repulsive wall keeps). Each particle within 2b of an end wall (x_lo, x_hi;
  ! -huge/huge: none) has a mirror image behind it, so a lattice stays flat up to the wall.
  ! The integral of D over the tank is the fluid volume exactly; depths below dx/4 are dry.
  subroutine surface_elevation_volume(n, x, mass, kind, rho0, dx, width, z_swl, x_lo, x_hi, ng, &
                                      xg, floor_z, eta)
    integer, intent(in) :: n, kind(n), ng
    real(dp), intent(in) :: x(n), mass(n), rho0, dx, width, z_swl, x_lo, x_hi, xg(ng), &
                            floor_z(ng)
    real(dp), intent(out) :: eta(ng)
    real(dp) :: depth(ng), v, xi(3)
    integer :: i, j
    depth = 0.0_dp
    do i = 1, n
      if (kind(i) /= KIND_FLUID) cycle
      v = mass(i) / rho0
      xi = [x(i), 2.0_dp * x_lo - x(i), 2.0_dp * x_hi - x(i)]
      do j = 1, 3
        if (j > 1 .and. abs(xi(j) - x(i)) >= 4.0_dp * width) cycle
        call deposit(xi(j), v)
      end do
    end do
    where (depth >= 0.25_dp * dx)
      eta = floor_z + depth - z_swl
    elsewhere
      eta = -huge(1.0_dp)
    end where

  contains

    ! depth(k) += v w(x_g(k) - xb) over the grid points within 2b of xb
    subroutine deposit(xb, vb)
      real(dp), intent(in) :: xb, vb
      real(dp) :: q, w, dxg
      integer :: k, k1, k2
      dxg = 1.0_dp
      if (ng > 1) dxg = xg(2) - xg(1)
      k1 = max(1, ceiling((xb - 2.0_dp * width - xg(1)) / dxg) + 1)
      k2 = min(ng, floor((xb + 2.0_dp * width - xg(1)) / dxg) + 1)
      do k = k1, k2
        q = abs(xg(k) - xb) / width
        if (q < 1.0_dp) then
          w = 1.0_dp - 1.5_dp * q * q + 0.75_dp * q**3
        else if (q < 2.0_dp) then
          w = 0.25_dp * (2.0_dp - q)**3
        else
          w = 0.0_dp
        end if
        depth(k) = depth(k) + vb * w * 2.0_dp / (3.0_dp * width)
      end do
    end subroutine deposit

  end subroutine surface_elevation_volume

end module sph_free_surface
