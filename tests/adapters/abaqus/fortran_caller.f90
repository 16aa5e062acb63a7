! fe_fortran_caller: calls libgapstiff_umat from Fortran exactly as Abaqus/Standard does
! (CALL UMAT(...) with the 37 arguments, CHARACTER*80 CMNAME whose hidden length gfortran
! appends, DDSDDE(NTENS,NTENS) column-major), and checks it against an independent Fortran
! implementation of Eq. (17) with sigma3 = p'.
program fortran_caller
  implicit none
  integer, parameter :: dp = kind(1.0d0)
  integer, parameter :: ntens = 6, nstatv = 5, nprops = 12
  real(dp) :: stress(ntens), statev(nstatv), ddsdde(ntens, ntens), sse, spd, scd, rpl
  real(dp) :: ddsddt(ntens), drplde(ntens), drpldt, stran(ntens), dstran(ntens), time(2)
  real(dp) :: dtime, temp, dtemp, predef(1), dpred(1), props(nprops), coords(3), drot(3, 3)
  real(dp) :: pnewdt, celent, dfgrd0(3, 3), dfgrd1(3, 3)
  character(len=80) :: cmname
  integer :: ndi, nshr, noel, npt, layer, kspt, jstep(4), kinc, fails
  real(dp) :: s0(ntens), g_expected, fd, h, sp(ntens), sm(ntens), tangent(ntens, ntens), rel

  props = [140.0_dp, 3.9_dp, 0.37_dp, 2.8_dp, 0.74_dp, 0.2_dp, 2650.0_dp, 2650.0_dp, &
           0.2_dp, 0.55_dp, 1.0e5_dp, 1.0_dp]
  cmname = 'GAPSTIFF'
  ndi = 3; nshr = 3; noel = 1; npt = 1; layer = 1; kspt = 1; jstep = [1, 1, 0, 0]; kinc = 1
  time = 0; dtime = 1; temp = 0; dtemp = 0; predef = 0; dpred = 0; coords = 0; celent = 1
  drot = 0; drot(1, 1) = 1; drot(2, 2) = 1; drot(3, 3) = 1
  dfgrd0 = drot; dfgrd1 = drot
  fails = 0

  ! 1. zero increment at p' = 100 kPa, e = e0: DDSDDE(4,4) = G of Eq. (17)
  s0 = 0; s0(1:3) = -1.0e5_dp
  dstran = 0
  call run(s0, dstran)
  g_expected = closed_form_g(props, 0.55_dp, 1.0e5_dp)
  rel = abs(ddsdde(4, 4) - g_expected) / g_expected
  print '(a, es24.16, a, es24.16, a, es9.2)', 'fortran: DDSDDE(4,4) = ', ddsdde(4, 4), &
        ', Eq. (17) in Fortran = ', g_expected, ', relative ', rel
  if (rel > 1.0e-12_dp) fails = fails + 1
  if (pnewdt < 1) fails = fails + 1

  ! 2. column-major DDSDDE(i,j) = d STRESS(i) / d DSTRAN(j): central differences on a finite
  ! increment with the midpoint rule, whose tangent is not symmetric
  dstran = [-3.0e-4_dp, 1.0e-4_dp, -0.5e-4_dp, 2.0e-4_dp, -1.0e-4_dp, 0.7e-4_dp]
  call run(s0, dstran)
  tangent = ddsdde
  h = 1.0e-8_dp
  dstran(1) = dstran(1) + h
  call run(s0, dstran)
  sp = stress
  dstran(1) = dstran(1) - 2 * h
  call run(s0, dstran)
  sm = stress
  fd = (sp(2) - sm(2)) / (2 * h)
  rel = abs(tangent(2, 1) - fd) / abs(fd)
  print '(a, es12.4, a, es12.4, a, es12.4)', 'fortran: DDSDDE(2,1) = ', tangent(2, 1), &
        ', FD = ', fd, ', DDSDDE(1,2) = ', tangent(1, 2)
  if (rel > 1.0e-6_dp) fails = fails + 1
  if (abs(tangent(1, 2) - tangent(2, 1)) <= 1.0e-9_dp * abs(tangent(2, 1))) then
    print '(a)', 'fortran: expected an unsymmetric midpoint tangent'
    fails = fails + 1
  end if

  ! 3. tension: the UMAT asks for a smaller increment instead of crashing
  s0 = 0; s0(1:3) = 5.0e3_dp
  dstran = 0
  call run(s0, dstran)
  print '(a, es10.2)', 'fortran: tension -> PNEWDT = ', pnewdt
  if (.not. (pnewdt < 1)) fails = fails + 1
  if (any(stress /= s0)) fails = fails + 1

  if (fails /= 0) then
    print '(a, i0, a)', 'fortran: ', fails, ' check(s) failed'
    error stop 1
  end if
  print '(a)', 'fortran: all checks passed'

contains

  subroutine run(s_start, de)
    real(dp), intent(in) :: s_start(ntens), de(ntens)
    stress = s_start
    stran = 0
    statev = 0
    sse = 0; spd = 0; scd = 0; rpl = 0; drpldt = 0; ddsddt = 0; drplde = 0
    pnewdt = 1.0e36_dp
    call umat(stress, statev, ddsdde, sse, spd, scd, rpl, ddsddt, drplde, drpldt, stran, de, &
              time, dtime, temp, dtemp, predef, dpred, cmname, ndi, nshr, ntens, nstatv, props, &
              nprops, coords, drot, pnewdt, celent, dfgrd0, dfgrd1, noel, npt, layer, kspt, &
              jstep, kinc)
  end subroutine run

  ! Eq. (17) with Eqs. (2), (3), (10)-(12), (16), sigma3 = p', mu_sigma = 1
  function closed_form_g(pr, e, p) result(g)
    real(dp), intent(in) :: pr(:), e, p
    real(dp) :: g, share, em, phia
    share = pr(6) * pr(7) / (pr(6) * pr(7) + (1 - pr(6)) * pr(8))
    em = e / (1 - share)
    phia = share / (1 + e)
    g = pr(1) * pr(11) * em**(-pr(2)) * (p / pr(11))**pr(3) * (pr(5) / (pr(5) - phia))**pr(4)
  end function closed_form_g
end program fortran_caller
