! Neighbour search (paper Fig. 2): a cell-linked list with square cells of the kernel
! support size (2h; 3h for the Gaussian), built by a counting sort so that the particles
! of one cell column are contiguous in memory (cells numbered z fastest: a flume is long
! in x, so contiguous shares of the sorted particles are slabs in x that touch along one
! column of cells), and the direct all-pairs search kept as the reference. The grid has a
! ring of empty ghost cells, so the 3x3 stencil needs no test.
! The force loop (forces.f90) visits each pair once, along the half stencil of each sorted
! particle (later particles of its own cell and the cell above, then the three cells of the
! next column), either straight from the cell list or from a Verlet list (Verlet 1967) with
! a skin: the pairs of the half stencil within (support + skin) h, in the sorted order they
! were found in, kept over the following evaluations until a particle has moved more than
! skin h / 2 since the list was made or one was removed. The pairs within the support are
! then the same set as a fresh search finds; only the order of the sums differs (round-off).
module sph_neighbours
  use pywrap_kinds, only: dp
  use sph_types, only: KIND_REMOVED, KIND_FLUID
  implicit none
  private
  public :: cell_list, build_cell_list, row_range, half_stencil_range, cell_of, &
            neighbours_all_pairs, neighbours_cells, pair_search, update_pair_search

  type cell_list
    integer :: ncx = 0, ncz = 0, nact = 0
    integer :: stride = 3               ! ncz + 2: from a cell to its neighbour in x
    real(dp) :: x0 = 0.0_dp, z0 = 0.0_dp, inv_cs = 1.0_dp
    integer, allocatable :: start(:)    ! start(c): first sorted slot of cell c, c = 0..ncell
    integer, allocatable :: order(:)    ! order(s): particle index in sorted slot s
    integer, allocatable :: cell(:)     ! cell(s): cell of sorted slot s
    integer, allocatable :: pc(:), cnt(:)   ! work: cell of each particle, counts per cell
  end type cell_list

  ! The candidate pairs of a force evaluation: the cell list (cells of the support, or of
  ! support + skin with the Verlet list), the Verlet list, and the threads' shares.
  type pair_search
    type(cell_list) :: cl
    ! Verlet list: partners of sorted slot sa in vlist(vstart(sa):vstart(sa + 1) - 1),
    ! fluid-fluid partners first, those with a wall particle from vsplit(sa) on; the
    ! positions and kinds when it was made
    integer, allocatable :: vstart(:), vsplit(:), vlist(:), kb(:)
    real(dp), allocatable :: xb(:), zb(:)
    logical :: listed = .false.
    ! thread t sums the pairs of slots lo(t)..hi(t), whole blocks of sorted particles, and
    ! touches partner slots up to reach(t) (the half stencil only looks forward)
    integer, allocatable :: lo(:), hi(:), reach(:)
    integer :: maxc = 0                 ! the longest candidate list of one particle
  end type pair_search

  ! thread shares are whole blocks of sorted particles
  integer, parameter :: BLOCK = 64

contains

  ! Counting sort of the active particles by cell; single_cell puts every particle in one
  ! cell, which turns the stencil loop into the all-pairs loop.
  subroutine build_cell_list(n, x, z, kind, xmin, xmax, zmin, zmax, csize, single_cell, cl)
    integer, intent(in) :: n, kind(n)
    real(dp), intent(in) :: x(n), z(n), xmin, xmax, zmin, zmax, csize
    logical, intent(in) :: single_cell
    type(cell_list), intent(inout) :: cl
    integer :: i, c, ncell, s

    if (single_cell) then
      cl%ncx = 1
      cl%ncz = 1
      cl%inv_cs = 0.0_dp
    else
      cl%ncx = max(1, int((xmax - xmin) / csize) + 1)
      cl%ncz = max(1, int((zmax - zmin) / csize) + 1)
      cl%inv_cs = 1.0_dp / csize
    end if
    cl%x0 = xmin
    cl%z0 = zmin
    cl%stride = cl%ncz + 2
    ncell = (cl%ncx + 2) * (cl%ncz + 2)
    ! the arrays are kept between calls of the same size (no fresh memory every step)
    if (allocated(cl%start)) then
      if (size(cl%start) /= ncell + 1 .or. size(cl%order) /= n) &
        deallocate(cl%start, cl%order, cl%cell, cl%pc, cl%cnt)
    end if
    if (.not. allocated(cl%start)) &
      allocate(cl%start(0:ncell), cl%order(n), cl%cell(n), cl%pc(n), cl%cnt(0:ncell))
    associate(pc => cl%pc, cnt => cl%cnt)
    cnt = 0
    do i = 1, n
      if (kind(i) == KIND_REMOVED) then
        pc(i) = -1
        cycle
      end if
      c = cell_of(cl, x(i), z(i))
      pc(i) = c
      cnt(c) = cnt(c) + 1
    end do
    cl%start(0) = 1
    do c = 1, ncell
      cl%start(c) = cl%start(c - 1) + cnt(c - 1)
    end do
    cl%nact = cl%start(ncell) - 1
    cnt(0:ncell - 1) = cl%start(0:ncell - 1)
    do i = 1, n
      c = pc(i)
      if (c < 0) cycle
      s = cnt(c)
      cl%order(s) = i
      cl%cell(s) = c
      cnt(c) = s + 1
    end do
    end associate
  end subroutine build_cell_list

  ! Cell of the point (x, z), points outside the grid in its edge cells.
  pure function cell_of(cl, x, z) result(c)
    type(cell_list), intent(in) :: cl
    real(dp), intent(in) :: x, z
    integer :: c, ix, iz
    ix = min(max(int((x - cl%x0) * cl%inv_cs), 0), cl%ncx - 1) + 1
    iz = min(max(int((z - cl%z0) * cl%inv_cs), 0), cl%ncz - 1) + 1
    c = iz + ix * cl%stride
  end function cell_of

  ! Sorted-slot range of the three cells (z - 1 .. z + 1) of the cell column d (-1, 0, 1)
  ! beside cell c: consecutive in memory.
  pure subroutine row_range(cl, c, d, s1, s2)
    type(cell_list), intent(in) :: cl
    integer, intent(in) :: c, d
    integer, intent(out) :: s1, s2
    integer :: cr
    cr = c + d * cl%stride
    s1 = cl%start(cr - 1)
    s2 = cl%start(cr + 2) - 1
  end subroutine row_range

  ! Sorted-slot range k of the half stencil of sorted slot sa, which meets each pair once:
  ! k = 1 the later slots of its own cell and the cell above, k = 2 the three cells of the
  ! next column (row_range); each consecutive in memory.
  pure subroutine half_stencil_range(cl, sa, k, s1, s2)
    type(cell_list), intent(in) :: cl
    integer, intent(in) :: sa, k
    integer, intent(out) :: s1, s2
    if (k == 1) then
      s1 = sa + 1
      s2 = cl%start(cl%cell(sa) + 2) - 1
    else
      call row_range(cl, cl%cell(sa), 1, s1, s2)
    end if
  end subroutine half_stencil_range

  ! The pairs of the current positions for nt threads: with dmax > 0 the Verlet list of
  ! reach rl, kept while no particle has moved more than dmax since it was made, else made
  ! anew; with dmax = 0 a fresh cell list of cells csize. single_cell: one cell, the
  ! all-pairs search.
  subroutine update_pair_search(n, x, z, kind, xmin, xmax, zmin, zmax, csize, rl, dmax, &
                                single_cell, nt, ps)
    integer, intent(in) :: n, kind(n), nt
    real(dp), intent(in) :: x(n), z(n), xmin, xmax, zmin, zmax, csize, rl, dmax
    logical, intent(in) :: single_cell
    type(pair_search), intent(inout) :: ps
    if (allocated(ps%lo)) then
      if (size(ps%lo) /= nt .or. size(ps%kb) /= n) &
        deallocate(ps%vstart, ps%vsplit, ps%vlist, ps%kb, ps%xb, ps%zb, ps%lo, ps%hi, ps%reach)
    end if
    if (.not. allocated(ps%lo)) then
      allocate(ps%vstart(n + 1), ps%vsplit(n), ps%vlist(max(1, 16 * n)), ps%kb(n), ps%xb(n), &
               ps%zb(n), ps%lo(nt), ps%hi(nt), ps%reach(nt))
      ps%listed = .false.
    end if
    if (dmax > 0.0_dp) then
      if (ps%listed) ps%listed = list_valid(n, x, z, kind, dmax, ps)
      if (.not. ps%listed) call build_verlet_list(n, x, z, kind, xmin, xmax, zmin, zmax, rl, &
                                                  single_cell, ps)
    else
      call build_cell_list(n, x, z, kind, xmin, xmax, zmin, zmax, csize, single_cell, ps%cl)
      call stencil_shares(ps)
    end if
  end subroutine update_pair_search

  ! Static shares of nt = size(lo) threads over the na sorted slots, whole blocks of BLOCK
  ! slots each: thread t takes slots lo(t)..hi(t) (none where hi(t) < lo(t)).
  pure subroutine block_shares(na, lo, hi)
    integer, intent(in) :: na
    integer, intent(out) :: lo(:), hi(:)
    integer :: it, nt, nblock
    nt = size(lo)
    nblock = (na + BLOCK - 1) / BLOCK
    do it = 1, nt
      lo(it) = ((it - 1) * nblock / nt) * BLOCK + 1
      hi(it) = min((it * nblock / nt) * BLOCK, na)
    end do
  end subroutine block_shares

  ! Thread shares of the cell-stencil search: static shares of whole blocks; the reach of a
  ! share is the end of the next column's cells beside its last particle. Also the longest
  ! candidate list of one particle (own cell and the one above, three cells of the next
  ! column).
  subroutine stencil_shares(ps)
    type(pair_search), intent(inout) :: ps
    integer :: it, na, stride, c, s1, s2
    na = ps%cl%nact
    stride = ps%cl%stride
    ps%maxc = 1
    do c = stride + 1, stride * (ps%cl%ncx + 1) - 2
      ps%maxc = max(ps%maxc, ps%cl%start(c + 2) - ps%cl%start(c) + &
                    ps%cl%start(c + stride + 2) - ps%cl%start(c + stride - 1))
    end do
    call block_shares(na, ps%lo, ps%hi)
    do it = 1, size(ps%lo)
      ps%reach(it) = ps%hi(it)
      if (ps%hi(it) >= ps%lo(it)) then
        call half_stencil_range(ps%cl, ps%hi(it), 2, s1, s2)
        ps%reach(it) = min(na, max(ps%hi(it), s2))
      end if
    end do
  end subroutine stencil_shares

  ! Whether the Verlet list of ps still holds every pair within the support: no particle
  ! has moved more than half the skin (dmax) since it was made and none was removed.
  function list_valid(n, x, z, kind, dmax, ps) result(ok)
    integer, intent(in) :: n, kind(n)
    real(dp), intent(in) :: x(n), z(n), dmax
    type(pair_search), intent(in) :: ps
    logical :: ok
    integer :: i, nbad
    real(dp) :: d2
    d2 = dmax * dmax
    nbad = 0
    !$omp parallel do schedule(static) reduction(+:nbad)
    do i = 1, n
      if (kind(i) /= ps%kb(i)) then
        nbad = nbad + 1
      else if ((x(i) - ps%xb(i))**2 + (z(i) - ps%zb(i))**2 > d2) then
        nbad = nbad + 1
      end if
    end do
    !$omp end parallel do
    ok = nbad == 0
  end function list_valid

  ! Verlet list of the half stencil: cells of the list's reach rl = (support + skin) h
  ! sorted as in build_cell_list; for each sorted slot, the later slots of its own cell and
  ! the cell above and the slots of the three cells of the next column within rl, pairs of
  ! two boundary particles left out (SPHysics ac_2D). Counted, then filled.
  subroutine build_verlet_list(n, x, z, kind, xmin, xmax, zmin, zmax, rl, single_cell, ps)
    integer, intent(in) :: n, kind(n)
    real(dp), intent(in) :: x(n), z(n), xmin, xmax, zmin, zmax, rl
    logical, intent(in) :: single_cell
    type(pair_search), intent(inout) :: ps
    integer :: na, sa, sb, k, s1, s2, cnt, cntw, it, i, fill
    real(dp) :: rl2, xa, za
    logical :: fa, fb
    call build_cell_list(n, x, z, kind, xmin, xmax, zmin, zmax, rl, single_cell, ps%cl)
    na = ps%cl%nact
    rl2 = rl * rl
    do fill = 0, 1
      !$omp parallel do schedule(static) private(i, sb, k, s1, s2, cnt, cntw, xa, za, fa, fb)
      do sa = 1, na
        i = ps%cl%order(sa)
        xa = x(i); za = z(i)
        fa = kind(i) == KIND_FLUID
        cnt = 0
        cntw = 0
        do k = 1, 2
          call half_stencil_range(ps%cl, sa, k, s1, s2)
          do sb = s1, s2
            fb = kind(ps%cl%order(sb)) == KIND_FLUID
            if (.not. (fa .or. fb)) cycle
            if ((xa - x(ps%cl%order(sb)))**2 + (za - z(ps%cl%order(sb)))**2 >= rl2) cycle
            if (fa .and. fb) then
              if (fill == 1) ps%vlist(ps%vstart(sa) + cnt) = sb
              cnt = cnt + 1
            else
              if (fill == 1) ps%vlist(ps%vsplit(sa) + cntw) = sb
              cntw = cntw + 1
            end if
          end do
        end do
        if (fill == 0) then
          ps%vstart(sa + 1) = cnt + cntw
          ps%vsplit(sa) = cnt
        end if
      end do
      !$omp end parallel do
      if (fill == 0) then
        ps%vstart(1) = 1
        ps%maxc = 1
        do sa = 1, na
          ps%maxc = max(ps%maxc, ps%vstart(sa + 1))
          ps%vsplit(sa) = ps%vstart(sa) + ps%vsplit(sa)
          ps%vstart(sa + 1) = ps%vstart(sa) + ps%vstart(sa + 1)
        end do
        if (size(ps%vlist) < ps%vstart(na + 1) - 1) then
          deallocate(ps%vlist)
          allocate(ps%vlist(ps%vstart(na + 1) - 1 + n))
        end if
      end if
    end do
    ! thread shares of whole blocks; partners reach forward only
    call block_shares(na, ps%lo, ps%hi)
    do it = 1, size(ps%lo)
      ps%reach(it) = ps%hi(it)
      do sa = ps%lo(it), ps%hi(it)
        if (ps%vstart(sa + 1) > ps%vstart(sa)) &
          ps%reach(it) = max(ps%reach(it), maxval(ps%vlist(ps%vstart(sa):ps%vstart(sa + 1) - 1)))
      end do
    end do
    ps%xb = x
    ps%zb = z
    ps%kb = kind
    ps%listed = .true.
  end subroutine build_verlet_list

  ! Reference: every pair tested, neighbours within radius (excluding itself).
  subroutine neighbours_all_pairs(n, x, z, kind, radius, maxn, nnb, nbr)
    integer, intent(in) :: n, kind(n), maxn
    real(dp), intent(in) :: x(n), z(n), radius
    integer, intent(out) :: nnb(n), nbr(maxn, n)
    integer :: a, b
    real(dp) :: r2max
    r2max = radius * radius
    nnb = 0
    nbr = 0
    do a = 1, n
      if (kind(a) == KIND_REMOVED) cycle
      do b = 1, n
        if (b == a .or. kind(b) == KIND_REMOVED) cycle
        call add_if_near(a, b, x, z, r2max, nnb, nbr)
      end do
    end do
  end subroutine neighbours_all_pairs

  ! Same neighbours from the cell-linked list.
  subroutine neighbours_cells(n, x, z, kind, radius, xmin, xmax, zmin, zmax, maxn, nnb, nbr)
    integer, intent(in) :: n, kind(n), maxn
    real(dp), intent(in) :: x(n), z(n), radius, xmin, xmax, zmin, zmax
    integer, intent(out) :: nnb(n), nbr(maxn, n)
    type(cell_list) :: cl
    integer :: sa, sb, a, b, dz, s1, s2
    real(dp) :: r2max
    call build_cell_list(n, x, z, kind, xmin, xmax, zmin, zmax, radius, .false., cl)
    r2max = radius * radius
    nnb = 0
    nbr = 0
    do sa = 1, cl%nact
      a = cl%order(sa)
      do dz = -1, 1
        call row_range(cl, cl%cell(sa), dz, s1, s2)
        do sb = s1, s2
          b = cl%order(sb)
          if (b == a) cycle
          call add_if_near(a, b, x, z, r2max, nnb, nbr)
        end do
      end do
    end do
  end subroutine neighbours_cells

  ! Particle b recorded as a neighbour of a where it lies within r2max of it: counted in
  ! nnb(a), listed in nbr(:, a) while there is room (the first size(nbr, 1)).
  pure subroutine add_if_near(a, b, x, z, r2max, nnb, nbr)
    integer, intent(in) :: a, b
    real(dp), intent(in) :: x(:), z(:), r2max
    integer, intent(inout) :: nnb(:), nbr(:, :)
    if ((x(a) - x(b))**2 + (z(a) - z(b))**2 < r2max) then
      nnb(a) = nnb(a) + 1
      if (nnb(a) <= size(nbr, 1)) nbr(nnb(a), a) = b
    end if
  end subroutine add_if_near

end module sph_neighbours
