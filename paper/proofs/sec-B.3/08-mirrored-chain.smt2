; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 08-mirrored-chain.smt2
; proof: sec-B.3 (claims: sec-B.3, sec-B.3-l1, sec-B.3-overlap)
; step 08-mirrored-chain: the main body's lines with multi-time rows (termwise): add and subtract the overlap, drop <M^t - P_hat^t, R_hat> <= 0, Hölder, ||R|| <= R_MAX, ||R - R_hat|| <= eps_R, and ||P^t - M^t||_1 = ||P^t||_1 - ||M^t||_1 with ||P^t_s||_1 = gamma^t
; lemmas: inner_bilinear, inner_sign, holder, overlap_split, stochastic_mass, series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (<= S1 S2)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const M Real) ; ||M^t_s||_1, the t-step overlap mass
(declare-const R_MAX Real) ; option rewards lie in [0, R_MAX]
(declare-const dinf Real) ; ||R - R_hat||_inf
(declare-const eps_R Real) ; option reward error
(declare-const i1 Real) ; <P^t - M^t, R>
(declare-const i2 Real) ; <M^t, R - R_hat>
(declare-const i3 Real) ; <M^t - P_hat^t, R_hat>
(declare-const nPM Real) ; ||P^t_s - M^t_s||_1
(declare-const nPt Real) ; ||P^t_s||_1
(declare-const rinf Real) ; ||R||_inf
(declare-const w Real) ; gamma^t
(declare-const x1 Real) ; <P^t_s, R>
(declare-const x4 Real) ; <P_hat^t_s, R_hat>
(assert (= (+ i1 i2 i3) (- x1 x4))) ; [lemma: inner_bilinear] the three terms of the add-and-subtract identity sum to x1 - x4
(assert (<= i3 0.0)) ; [lemma: inner_sign] M^t <= P_hat^t entrywise, R_hat >= 0
(assert (and (<= i1 (* nPM rinf)) (<= (- i1) (* nPM rinf)) (>= nPM 0.0) (>= rinf 0.0))) ; [lemma: holder]
(assert (and (<= i2 (* M dinf)) (<= (- i2) (* M dinf)) (>= M 0.0) (>= dinf 0.0))) ; [lemma: holder]
(assert (and (>= rinf 0.0) (<= rinf R_MAX))) ; [premise: B.3] option rewards in [0, R_MAX]
(assert (<= dinf eps_R)) ; [premise: Eq. B.1]
(assert (and (= nPM (- nPt M)) (>= M 0.0) (>= nPM 0.0))) ; [lemma: overlap_split]
(assert (= nPt w)) ; [lemma: stochastic_mass] augmented rows have mass gamma, so rows of the t-th power have mass gamma^t
(define-fun goal () Bool (<= (- x1 x4) (+ (* R_MAX w) (* (- eps_R R_MAX) M))))
(assert (not goal))
(check-sat)
