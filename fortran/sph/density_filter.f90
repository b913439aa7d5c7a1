! Density re-initialisation every N steps (Colagrossi & Landrini 2003, as in SPHysics):
! zeroth-order Shepard filter, rho_a = sum_b m_b W_ab / sum_b (m_b/rho_b) W_ab, or the
! first-order moving-least-squares (MLS) filter, rho_a = sum_b m_b W^MLS_ab with
! W^MLS_ab = (beta_0 + beta_1 (x_a - x_b) + beta_2 (z_a - z_b)) W_ab, beta = A^-1 (1, 0, 0),
! A = sum_b W_ab (m_b/rho_b) [1, dx, dz]^T [1, dx, dz] (Dilts 1999). Self term included.
! 'shepard' and 'mls' are SPHysics v2.2's (densityFilter_*_2D): fluid particles, sums over
! fluid particles only, the density itself.
!
! Ours ('shepard_hydrostatic') filters the departure from the hydrostatic density rho_h(z)
! (eos.f90), then adds rho_h(z_a) back, with dynamic wall particles in the sums:
! rho_a = rho_h(z_a) + sum_b V_b (rho_b - rho_h(z_b)) W_ab / sum_b V_b W_ab. Filtering the density itself gives a free-surface particle, whose truncated
! support holds only deeper and hydrostatically denser neighbours, their mean density, i.e.
! the pressure of about h/2 of water, at every filter call, and the surface layer expands by
! that ratchet (docs/numerics_sph.md). In the interior rho_h is linear over a support and the
! filter is unchanged to second order; a hydrostatic state is kept exactly, a uniform one
! only without gravity.
module sph_density_filter
  use pywrap_kinds, only: dp
  use sph_types, only: sph_settings, KIND_FLUID, BC_DYNAMIC, FILTER_MLS, &
                       FILTER_SHEPARD_HYDROSTATIC
  use sph_kernels, only: kernel_table, table_lookup
  use sph_neighbours, only: cell_list, build_cell_list, row_range
  use sph_forces, only: cell_size
  use sph_eos, only: tait_hydrostatic_density
  implicit none
  private
  public :: density_filter

contains

  ! Colagrossi & Landrini (2003) eqs. (3.4) (Shepard) and (3.5)-(3.7) (MLS), fluid particles.
  subroutine density_filter(n, x, z, rho, mass, kind, s, tab)
    integer, intent(in) :: n, kind(n)
    real(dp), intent(in) :: x(n), z(n), mass(n)
    real(dp), intent(inout) :: rho(n)
    type(sph_settings), intent(in) :: s
    type(kernel_table), intent(in) :: tab
    type(cell_list) :: cl
    real(dp), allocatable :: rnew(:), wgt(:), rh(:)
    integer :: sa, a
    real(dp) :: num, den, m(6), beta(3), det
    logical :: mls, hydro
    call build_cell_list(n, x, z, kind, s%xmin, s%xmax, s%zmin, s%zmax, cell_size(s), &
                         .false., cl)
    allocate(rnew(n), wgt(n), rh(n))
    rnew = rho
    mls = s%filter_kind == FILTER_MLS
    hydro = s%filter_kind == FILTER_SHEPARD_HYDROSTATIC
    if (hydro) then
      ! with the scalar pow of the initial state (the vector one of the maths library rounds
      ! otherwise, and a hydrostatic state would no longer be kept to the bit)
!GCC$ novector
      do a = 1, n
        rh(a) = tait_hydrostatic_density(z(a), s%z_swl, s%rho0, s%b_tait, s%gamma, s%g)
      end do
      ! a dry boundary particle (above the still water, at rho0) departs by nothing
      where (kind /= KIND_FLUID) rh = max(rh, s%rho0)
    else
      rh = 0.0_dp
    end if
    do a = 1, n
      wgt(a) = merge(1.0_dp, 0.0_dp, kind(a) == KIND_FLUID .or. &
                     (hydro .and. s%boundary == BC_DYNAMIC))
    end do
    !$omp parallel do schedule(dynamic, 64) default(shared) &
    !$omp private(sa, a, num, den, m, beta, det)
    do sa = 1, cl%nact
      a = cl%order(sa)
      if (kind(a) /= KIND_FLUID) cycle
      call support_sums(a, sa, .false., beta, num, den, m)
      if (mls) then
        ! beta = first column of A^-1 (cofactors of the symmetric 3x3 matrix)
        beta(1) = m(4) * m(6) - m(5) * m(5)
        beta(2) = m(3) * m(5) - m(2) * m(6)
        beta(3) = m(2) * m(5) - m(3) * m(4)
        det = m(1) * beta(1) + m(2) * beta(2) + m(3) * beta(3)
        ! fall back to Shepard where A is near singular (isolated particles, thin jets)
        if (abs(det) > 1.0e-3_dp * m(1) * m(4) * m(6)) then
          beta = beta / det
          call support_sums(a, sa, .true., beta, num, den, m)
          rnew(a) = rh(a) + num
          cycle
        end if
      end if
      if (den > 0.0_dp) rnew(a) = rh(a) + num / den
    end do
    !$omp end parallel do
    rho = rnew

  contains

    ! Sums over the support of particle a (sorted slot sa), V_b = m_b / rho_b, the weight
    ! wgt_b (which particles count), the departure d_b = rho_b - rho_h(z_b) (rho_h = 0 but
    ! for 'shepard_hydrostatic'): without mls_beta, eq. (3.4)'s sum_b V_b d_b W_ab in num,
    ! sum_b V_b W_ab in den and (MLS) the matrix A of eq. (3.7), A11, A12, A13, A22, A23, A33
    ! in m; with mls_beta, eq. (3.5)'s sum_b V_b d_b W^MLS_ab of the given beta in num.
    subroutine support_sums(a, sa, mls_beta, beta, num, den, m)
      integer, intent(in) :: a, sa
      logical, intent(in) :: mls_beta
      real(dp), intent(in) :: beta(3)
      real(dp), intent(out) :: num
      real(dp), intent(inout) :: den, m(6)
      integer :: sb, b, dz, s1, s2
      real(dp) :: r2, wk, fk, ddx, ddz, v
      num = 0.0_dp
      if (.not. mls_beta) then
        den = 0.0_dp
        m = 0.0_dp
      end if
      do dz = -1, 1
        call row_range(cl, cl%cell(sa), dz, s1, s2)
        do sb = s1, s2
          b = cl%order(sb)
          ddx = x(a) - x(b)
          ddz = z(a) - z(b)
          r2 = ddx * ddx + ddz * ddz
          if (r2 >= tab%r2max) cycle
          call table_lookup(tab, r2, wk, fk)
          if (mls_beta) then
            num = num + mass(b) / rho(b) * (rho(b) - rh(b)) * wk * wgt(b) * &
                  (beta(1) + beta(2) * ddx + beta(3) * ddz)
            cycle
          end if
          wk = wk * wgt(b)
          v = mass(b) / rho(b) * wk
          num = num + v * (rho(b) - rh(b))
          den = den + v
          ! the moment matrix only for MLS
          if (mls) m = m + v * [1.0_dp, ddx, ddz, ddx * ddx, ddx * ddz, ddz * ddz]
        end do
      end do
    end subroutine support_sums
  end subroutine density_filter

end module sph_density_filter
