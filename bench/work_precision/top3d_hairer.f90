! The 3-D top (Bog2) of examples/top-3d.toml integrated over [0, XEND] by Hairer's dop853.f
! or dopri5.f (bench/hairer/). Usage: top3d_hairer METHOD RTOL ATOL XEND, METHOD = dop853 or
! dopri5. Prints the final packed state (Omega_12, Omega_13, Omega_23, P_11, P_12, P_13, P_22,
! P_23, P_33, the packing of dressing's top) on one line, then the accepted steps, the rejected
! steps, the right-hand sides and the integration time in seconds.
!
! Built in double precision with `gfortran -O3 -march=native`, and in quad precision with
! `-freal-8-real-16` as well (every DOUBLE PRECISION entity and D-literal of both files becomes
! REAL(16)): the reference solution of bench/work_precision.py.
program top3d_hairer
  implicit none
  integer, parameter :: n = 9, lwork = 11*n + 21, liwork = 21
  double precision :: y(n), work(lwork), rtol, atol, x, xend, rpar(1)
  integer :: iwork(liwork), ipar(1), idid
  integer(8) :: c0, c1, rate
  character(len=64) :: arg, method
  external fcn, solout

  call get_command_argument(1, method)
  call get_command_argument(2, arg)
  read (arg, *) rtol
  call get_command_argument(3, arg)
  read (arg, *) atol
  call get_command_argument(4, arg)
  read (arg, *) xend

  ! Omega = [[0,0,1],[0,0,1],[-1,-1,0]], P = [[8,1,2],[1,0,1],[2,1,-8]]
  y = (/ 0d0, 1d0, 1d0, 8d0, 1d0, 2d0, 0d0, 1d0, -8d0 /)
  work = 0d0
  iwork = 0
  iwork(1) = 100000000          ! no step limit in practice (the default is 1e5)
  if (kind(rtol) > 8) work(1) = 1d-33   ! unit roundoff of REAL(16)
  x = 0d0
  call system_clock(c0, rate)
  if (trim(method) == 'dop853') then
    call dop853(n, fcn, x, y, xend, rtol, atol, 0, solout, 0, work, lwork, iwork, liwork, &
                rpar, ipar, idid)
  else if (trim(method) == 'dopri5') then
    call dopri5(n, fcn, x, y, xend, rtol, atol, 0, solout, 0, work, lwork, iwork, liwork, &
                rpar, ipar, idid)
  else
    write (0, *) 'unknown method ', trim(method)
    stop 2
  end if
  call system_clock(c1)
  if (idid < 0) then
    write (0, *) 'integration failed, idid = ', idid
    stop 1
  end if
  write (*, '(9ES44.34E3)') y
  write (*, '(3I12, ES14.5)') iwork(19), iwork(20), iwork(17), dble(c1 - c0)/dble(rate)
end program top3d_hairer

! (Bog2) with J = diag(1, 2, 3): M = J Omega + Omega J, M' = [M, Omega] - [P, J],
! P' = [P, Omega], on the packed coordinates; the same formulas and order of operations as
! dressing's fixed-size right-hand side (crates/dressing/src/top.rs).
subroutine fcn(n, x, y, f, rpar, ipar)
  implicit none
  integer, parameter :: d = 3
  integer :: n, ipar(*), i, k, l, m
  double precision :: x, y(n), f(n), rpar(*)
  double precision :: om(d, d), p(d, d), mm(d, d), jj(d), s
  jj = (/ 1d0, 2d0, 3d0 /)
  m = 0
  do i = 1, d
    om(i, i) = 0d0
    do k = i + 1, d
      m = m + 1
      om(i, k) = y(m)
      om(k, i) = -y(m)
    end do
  end do
  do i = 1, d
    do k = i, d
      m = m + 1
      p(i, k) = y(m)
      p(k, i) = y(m)
    end do
  end do
  do k = 1, d
    do i = 1, d
      mm(i, k) = (jj(i) + jj(k)) * om(i, k)
    end do
  end do
  m = 0
  do i = 1, d
    do k = i + 1, d
      s = 0d0
      do l = 1, d
        s = s + mm(i, l) * om(l, k)
      end do
      do l = 1, d
        s = s - om(i, l) * mm(l, k)
      end do
      m = m + 1
      f(m) = (s - p(i, k) * (jj(k) - jj(i))) / (jj(i) + jj(k))
    end do
  end do
  do i = 1, d
    do k = i, d
      s = 0d0
      do l = 1, d
        s = s + p(i, l) * om(l, k)
      end do
      do l = 1, d
        s = s - om(i, l) * p(l, k)
      end do
      m = m + 1
      f(m) = s
    end do
  end do
end subroutine fcn

subroutine solout(nr, xold, x, y, n, con, icomp, nd, rpar, ipar, irtrn)
  implicit none
  integer :: nr, n, nd, icomp(nd), ipar(*), irtrn
  double precision :: xold, x, y(n), con(*), rpar(*)
  irtrn = 0
end subroutine solout
