! Periodic numerical filter: the Shapiro (1970) low-pass filters of order 4 and 8,
!   order 4: f_i <- f_i - (delta^2)^2 f_i / 16,   response 1 - sin^4(k dx / 2),
!   order 8: f_i <- f_i - (delta^2)^4 f_i / 256,  response 1 - sin^8(k dx / 2),
! (delta^2 f_i = f_{i-1} - 2 f_i + f_{i+1}); both remove the 2 dx mode of the
! collocated grid entirely. A wave of N points per wavelength loses sin^4(pi/N) of
! its amplitude per application of order 4 (3e-4 at N = 23, the paper grid's waves
! near breaking), sin^8(pi/N) with order 8 (1e-7): the 8th-order filter removes the
! same grid mode and leaves the resolved waves and their first harmonics alone.
! Mirror ghosts at walls keep the sum of eta (volume) exactly unchanged. It is
! applied at the cells of a mask (wet cells every filter_every steps, and every
! step in the swash zone, where the non-dispersive equations with centred
! differences have no dissipation of their own).
! It is applied in flux form: (delta^2)^p f_i / 4^p = F_{i+1/2} - F_{i-1/2} with
! F_{i+1/2} = (q_{i+1} - q_i) / 4^p, q = (delta^2)^(p-1) f (p = 2 or 4), which
! is the point form above wherever every face is open. A face next to a dry cell
! (shoreline.f90) carries no flux (the mass flux of a dry cell is zero too,
! equations.f90): the filter moves water
! only between wet cells and so conserves it at a shoreline too, where the point
! form would read the dry cell's extrapolated surface (not water) and, at a wall
! whose end cell is dry, add water to its wet neighbour at every step.
module bous_filter
  use pywrap_kinds, only: dp
  implicit none
  private
  public :: shapiro_filter

contains

  pure subroutine shapiro_filter(n, f, parity_l, parity_r, mask, wet, order)
    integer, intent(in) :: n, parity_l, parity_r, order
    real(dp), intent(inout) :: f(n)
    integer, intent(in) :: mask(n)   ! 1 where the filter applies
    integer, intent(in) :: wet(n)    ! 0 at dry cells: no flux across their faces
    real(dp) :: g(-3:n+4), q(0:n+1), flux(0:n), w(0:3)
    integer :: i, k, half
    half = merge(4, 2, order == 8)
    ! q = (delta^2)^(half-1) f from the weights of the binomial (delta^2)^(half-1)
    w = 0.0_dp
    if (half == 4) then
      w(0:3) = [-20.0_dp, 15.0_dp, -6.0_dp, 1.0_dp] / 256.0_dp
    else
      w(0:1) = [-2.0_dp, 1.0_dp] / 16.0_dp
    end if
    g(1:n) = f
    ! ghosts: mirror with parity at walls, point-symmetric extension at open ends
    do k = 1, half
      if (parity_l /= 0) then
        g(1-k) = parity_l * f(1+k)
      else
        g(1-k) = 2.0_dp * f(1) - f(1+k)
      end if
      if (parity_r /= 0) then
        g(n+k) = parity_r * f(n-k)
      else
        g(n+k) = 2.0_dp * f(n) - f(n-k)
      end if
    end do
    do i = 0, n + 1
      q(i) = w(0) * g(i)
      do k = 1, half - 1
        q(i) = q(i) + w(k) * (g(i-k) + g(i+k))
      end do
    end do
    ! F_{i+1/2}; the faces beyond the ends are the mirrors' (or extensions')
    do i = 0, n
      flux(i) = q(i+1) - q(i)
      if (i >= 1 .and. i <= n - 1) then
        if (wet(i) == 0 .or. wet(i+1) == 0) flux(i) = 0.0_dp
      end if
    end do
    do i = 1, n
      if (mask(i) == 0) cycle
      if (wet(i) == 0) cycle
      f(i) = f(i) - (flux(i) - flux(i-1))
    end do
  end subroutine shapiro_filter

end module bous_filter
