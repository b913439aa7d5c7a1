! Density diffusion in the continuity equation (delta-SPH):
!   d rho_a/dt = sum_b m_b v_ab . grad_a W_ab + D_a,
!   D_a = delta h c0 sum_b psi_ab . grad_a W_ab V_b,   V_b = m_b / rho_b,
! Molteni & Colagrossi (2009): psi_ab = 2 (rho_b - rho_a) (r_b - r_a) / |r_ab|^2;
! Fourtakas et al. (2019), the form of DualSPHysics (DensityDT = 2, 3):
!   psi_ab = 2 (rho_b - rho_a - rho^H_ba) (r_b - r_a) / |r_ab|^2,
!   rho^H_ba = rho0 [ (1 + rho0 g (z_a - z_b) / B)^(1/gamma) - 1 ],
! the hydrostatic density difference of the Tait law (eq. 12), so that a hydrostatic state
! has D_a = 0 also where the support is truncated (free surface, walls), where Molteni's term
! pulls the density towards the neighbours' mean. With grad_a W_ab = (r_a - r_b) F_ab
! (F = (1/r) dW/dr) the pair term is psi_ab . grad_a W_ab = -2 (rho_b - rho_a - rho^H_ba) F_ab.
! Which pairs and particles, as DualSPHysics v5.4 (JSphCpu::InteractionForcesFluid): D_a
! sums fluid neighbours only, and only fluid particles receive it, with
! - 'fourtakas' (its DensityDT = 2, DDT2): only the inner fluid, a fluid particle with a
!   dynamic wall particle within its support getting no D_a at all;
! - 'fourtakas_full' (DensityDT = 3, DDT2Full): every fluid particle;
! - 'molteni' (DensityDT = 1): with the walls' continuity density (DBC) the inner fluid only,
!   as 'fourtakas'; with mDBC's wall densities every fluid particle, its wall neighbours in
!   the sum;
! - 'fourtakas_walls' (ours): every fluid particle, its dynamic wall neighbours in the sum.
module sph_density_diffusion
  use pywrap_kinds, only: dp
  implicit none
  private
  public :: DD_NONE, DD_MOLTENI, DD_FOURTAKAS, DD_FOURTAKAS_FULL, diffusion_params, &
            DD_FOURTAKAS_WALLS, make_diffusion_params, density_diffusion_rate, &
            hydrostatic_density_difference

  integer, parameter :: DD_NONE = 0, DD_MOLTENI = 1, DD_FOURTAKAS = 2, DD_FOURTAKAS_FULL = 3, &
                        DD_FOURTAKAS_WALLS = 4

  ! What the pair loop needs: the kind, coef = 2 delta h c0, and for the hydrostatic part
  ! rho0, rho0 g / B and 1/gamma.
  type diffusion_params
    integer :: kind = DD_NONE
    logical :: walls = .false.          ! pairs with (dynamic) wall particles included
    logical :: inner = .false.          ! none for a fluid particle with a wall neighbour
    real(dp) :: coef = 0.0_dp
    real(dp) :: rho0 = 1000.0_dp
    real(dp) :: gz = 0.0_dp
    real(dp) :: inv_gamma = 1.0_dp / 7.0_dp
  end type diffusion_params

contains

  ! dynamic: dynamic wall particles (they carry a density); mdbc: theirs from mDBC.
  pure function make_diffusion_params(kind, delta, h, c0, rho0, g, b_tait, gamma, dynamic, &
                                      mdbc) result(p)
    integer, intent(in) :: kind
    real(dp), intent(in) :: delta, h, c0, rho0, g, b_tait, gamma
    logical, intent(in) :: dynamic, mdbc
    type(diffusion_params) :: p
    p%kind = kind
    p%walls = dynamic .and. ((kind == DD_MOLTENI .and. mdbc) .or. kind == DD_FOURTAKAS_WALLS)
    p%inner = dynamic .and. ((kind == DD_MOLTENI .and. .not. mdbc) .or. kind == DD_FOURTAKAS)
    p%coef = 2.0_dp * delta * h * c0
    p%rho0 = rho0
    p%gz = 0.0_dp
    if (kind == DD_FOURTAKAS .or. kind == DD_FOURTAKAS_FULL .or. kind == DD_FOURTAKAS_WALLS) &
      p%gz = rho0 * g / b_tait
    p%inv_gamma = 1.0_dp / gamma
  end function make_diffusion_params

  ! Fourtakas et al. (2019): rho^H_ba, dz = z_a - z_b (zero for Molteni's form).
  pure function hydrostatic_density_difference(p, dz) result(drh)
    type(diffusion_params), intent(in) :: p
    real(dp), intent(in) :: dz
    real(dp) :: drh
    drh = 0.0_dp
    if (p%gz /= 0.0_dp) drh = p%rho0 * ((1.0_dp + p%gz * dz)**p%inv_gamma - 1.0_dp)
  end function hydrostatic_density_difference

  ! One neighbour's share of D_a (Molteni & Colagrossi 2009; Fourtakas et al. 2019): -coef (rho_b - rho_a - rho^H_ba) F_ab m_b / rho_b, dz = z_a - z_b.
  pure function density_diffusion_rate(p, rho_a, rho_b, dz, f, m_b) result(d)
    type(diffusion_params), intent(in) :: p
    real(dp), intent(in) :: rho_a, rho_b, dz, f, m_b
    real(dp) :: d
    d = -p%coef * (rho_b - rho_a - hydrostatic_density_difference(p, dz)) * f * m_b / rho_b
  end function density_diffusion_rate

end module sph_density_diffusion
