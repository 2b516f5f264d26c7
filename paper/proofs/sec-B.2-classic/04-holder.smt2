; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 04-holder.smt2
; proof: sec-B.2-classic (claims: sec-B.2-classic)
; step 04-holder: lines 4-5: Hölder, ||P - P_hat||_1 <= eps_T, ||P_hat_s||_1 = 1
; lemmas: stochastic_mass, holder
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const D1 Real) ; ||V_{h+1} - V_hat_{h+1}||_inf
(declare-const H Real) ; the horizon, an integer >= 1
(declare-const ac Real) ; <P_s, V_{h+1} - k 1>
(declare-const b Real) ; <P_hat^{pi_h}_s, V_{h+1}>
(declare-const bc Real) ; <P_hat_s, V_{h+1} - k 1>
(declare-const c Real) ; <P_hat^{pi_h}_s, V_hat_{h+1}>
(declare-const cinf Real) ; ||V_{h+1} - k 1||_inf
(declare-const e Real) ; ||P^{pi_h}_s - P_hat^{pi_h}_s||_1
(declare-const eps_R Real) ; sup reward error at every step
(declare-const eps_T Real) ; L1 transition error at every step
(declare-const h Real) ; the step, 0 <= h <= H - 1
(declare-const k Real) ; the midpoint (H - h - 1)/2
(assert (and (>= H 1.0) (>= h 0.0) (<= h (- H 1.0)))) ; [domain] 0 <= h <= H - 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (>= eps_R 0.0)) ; [domain] eps_R >= 0
(assert (= k (/ (- (- H h) 1.0) 2.0))) ; [definition: the midpoint of [0, H - h - 1]]
(assert (and (<= (- ac bc) (* e cinf))
     (<= (- (- ac bc)) (* e cinf))
     (>= e 0.0)
     (>= cinf 0.0))) ; [lemma: holder]
(assert (and (<= (- b c) (* 1.0 D1)) (<= (- (- b c)) (* 1.0 D1)) true (>= D1 0.0))) ; [lemma: holder] ||P_hat_s||_1 = 1
(assert (and (>= e 0.0) (<= e eps_T))) ; [premise: Eq. 4.2 at step h]
(assert (<= cinf k)) ; [step: 03-centred-range]
(define-fun goal () Bool (let ((a!1 (+ eps_R
              (ite (>= (- ac bc) 0.0) (- ac bc) (- (- ac bc)))
              (ite (>= (- b c) 0.0) (- b c) (- (- b c)))))
      (a!2 (/ (* eps_T (- (- H h) 1.0)) 2.0)))
  (<= a!1 (+ eps_R a!2 D1))))
(assert (not goal))
(check-sat)
